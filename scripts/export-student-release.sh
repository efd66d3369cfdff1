#!/usr/bin/env bash
# Writes the student release of this course: what students clone (or what GitHub
# Classroom's template repository holds).
#
#   scripts/export-student-release.sh OUT_DIR             from HEAD (git archive)
#   scripts/export-student-release.sh --rev v1.2 OUT_DIR  from another commit
#   scripts/export-student-release.sh --worktree OUT_DIR  from what `git add -A` would commit
#                                     (to try uncommitted changes; the tests use it)
#   scripts/export-student-release.sh --keep-hidden OUT_DIR
#                                     also the hidden tests (the Gradescope bundle's tree)
#   scripts/export-student-release.sh --leave-out hidden,after_due_date OUT_DIR
#                                     which visibilities to keep from students (default hidden)
#
# A release is made from a commit, so an untracked or half-edited file in your checkout
# never leaks into it; --worktree takes the working tree's files that git tracks or would
# track (`git ls-files --cached --others --exclude-standard`: never ignored ones, never build/).
# Left out, and listed at the end:
#   - solutions/;
#   - the tests whose visibility is left out (default: "hidden"): their rubric entries
#     and their references (grader/references/<id>.png|json), unless a kept test shares
#     that reference;
#   - staff-only parts of tests/: every folder but tests/data/ (test submissions, seeded
#     bugs and hostile submissions are modules built over solutions/; tests/cmake/ holds
#     the staff areas) and every test source that tests/CMakeLists.txt builds only under
#     CG_HAVE_SOLUTIONS; the framework's own tests stay, so the release's
#     `cmake --preset dev` still configures, builds and tests;
#   - staff scripts (grading the solutions, this export, Gradescope, class grading) and
#     staff CI (.ci/, workflows other than .github/workflows/classroom.yml).
# Rewritten: grader/rubric.json (without the left-out tests), CMakePresets.json (without
# the presets that build solutions/), README.md (without its course-staff section).
set -euo pipefail

usage() {
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

rev="HEAD"
worktree=0
keep_hidden=0
leave_out="hidden"
out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rev) rev="${2:?--rev needs a commit}"; shift 2 ;;
    --worktree) worktree=1; shift ;;
    --keep-hidden) keep_hidden=1; shift ;;
    --leave-out) leave_out="${2:?--leave-out needs a list}"; shift 2 ;;
    -h|--help) usage ;;
    -*) echo "export-student-release: unknown option $1" >&2; usage ;;
    *) [[ -z "$out" ]] || usage; out="$1"; shift ;;
  esac
done
[[ -n "$out" ]] || usage
[[ $keep_hidden -eq 1 ]] && leave_out=""

repo="$(cd "$(dirname "$0")/.." && pwd)"
if ! git -C "$repo" rev-parse --git-dir >/dev/null 2>&1; then
  echo "export-student-release: $repo is not a git checkout (the release is made from what git tracks)" >&2
  exit 1
fi
if [[ -e "$out" && -n "$(ls -A "$out" 2>/dev/null)" ]]; then
  echo "export-student-release: $out exists and is not empty; give a new or empty folder" >&2
  exit 1
fi
mkdir -p "$out"
out="$(cd "$out" && pwd)"
case "$out/" in
  "$repo/"*) [[ "$out" == "$repo/build/"* ]] || {
      echo "export-student-release: write the release outside the tree (or under build/), not $out" >&2; exit 1; } ;;
esac

# 1. The files of the commit (or of the working tree), into OUT_DIR.
if [[ $worktree -eq 0 ]]; then
  git -C "$repo" archive --format=tar "$rev" | tar -x -C "$out"
  source_desc="commit $(git -C "$repo" rev-parse --short "$rev")"
  dirty="$(git -C "$repo" status --porcelain --untracked-files=no | wc -l)"
  if [[ "$dirty" -gt 0 && "$rev" == "HEAD" ]]; then
    source_desc+="; not in it: uncommitted changes to $dirty tracked files (commit them, or --worktree)"
  fi
else
  (cd "$repo" && git ls-files -z --cached --others --exclude-standard | while IFS= read -r -d '' f; do
      [[ -e "$f" || -L "$f" ]] && printf '%s\0' "$f"  # a tracked file deleted here stays out
    done | xargs -0 -r cp -P --parents -t "$out")
  source_desc="the working tree of $(git -C "$repo" rev-parse --short HEAD) (tracked and untracked, not ignored, files)"
fi

# 2. Leave out what students must not get, rewrite what refers to it, and say so.
python3 - "$out" "$leave_out" "$source_desc" <<'PY'
import json, os, re, shutil, sys

out, leave_out, source_desc = sys.argv[1], sys.argv[2], sys.argv[3]
hidden_vis = {v.strip() for v in leave_out.split(",") if v.strip()}
left_out = []  # (path, why)

def remove(rel, why):
    path = os.path.join(out, rel)
    if os.path.isdir(path) and not os.path.islink(path):
        count = sum(len(files) for _, _, files in os.walk(path))
        shutil.rmtree(path)
        left_out.append((rel.rstrip("/") + "/", f"{why} ({count} files)"))
    elif os.path.lexists(path):
        os.remove(path)
        left_out.append((rel, why))

# Staff-only folders and files.
remove("solutions", "the staff solutions")
remove("tests/submissions", "test submissions: course modules built over solutions/")
remove("tests/mutants", "seeded bugs: mutations of solutions/")
remove("tests/cmake", "the staff areas of the test suite")
tests_dir = os.path.join(out, "tests")
if os.path.isdir(tests_dir):
    for name in sorted(os.listdir(tests_dir)):
        if name != "data" and os.path.isdir(os.path.join(tests_dir, name)):
            remove(f"tests/{name}", "staff tests (built from tests/cmake/ or over solutions/)")
remove(".ci", "the staff repository's CI")
for rel, why in [("scripts/main.sh", "grades solutions/"),
                 ("scripts/export-student-release.sh", "makes this release"),
                 ("scripts/gradescope", "the Gradescope autograder bundle"),
                 ("scripts/grade-class.sh", "grades a class's submissions"),
                 ("bench/class_batch.sh", "class-scale grading benchmark, over solutions/ and tests/mutants")]:
    remove(rel, "staff: " + why)
workflows = os.path.join(out, ".github", "workflows")
if os.path.isdir(workflows):
    for name in sorted(os.listdir(workflows)):
        if name != "classroom.yml":
            remove(f".github/workflows/{name}", "staff CI workflow (students get classroom.yml only)")

# tests/: keep the tests that tests/CMakeLists.txt builds without solutions/, drop the
# sources of those it builds only under CG_HAVE_SOLUTIONS.
tests_cmake = os.path.join(out, "tests", "CMakeLists.txt")
if os.path.exists(tests_cmake):
    depth, guard, kept = 0, None, set()
    for line in open(tests_cmake, encoding="utf-8"):
        code = line.split("#", 1)[0]
        if re.match(r"\s*if\s*\(", code):
            depth += 1
            if guard is None and "CG_HAVE_SOLUTIONS" in code:
                guard = depth
        m = re.match(r"\s*cg_add_catch_test\s*\(\s*([A-Za-z0-9_]+)", code)
        if m and guard is None:
            kept.add(m.group(1) + ".cpp")
        if re.match(r"\s*endif\s*\(", code):
            if guard == depth:
                guard = None
            depth -= 1
    for name in sorted(os.listdir(os.path.join(out, "tests"))):
        if name.startswith("test_") and name.endswith(".cpp") and name not in kept:
            remove(f"tests/{name}", "test not built without solutions/ (CG_HAVE_SOLUTIONS, or tests/cmake/)")

# The rubric: without the tests students do not get, and their references.
rubric_path = os.path.join(out, "grader", "rubric.json")
rubric = json.load(open(rubric_path, encoding="utf-8"))
default_vis = rubric.get("defaults", {}).get("visibility", "visible")
def vis(t): return t.get("visibility", default_vis)
def reference_of(t):
    kind = t.get("kind")
    if kind == "image": return t["id"] + ".png"
    if kind == "numeric": return t.get("reference", t["id"]) + ".json"
    return None
kept = [t for t in rubric["tests"] if vis(t) not in hidden_vis]
dropped = [t for t in rubric["tests"] if vis(t) in hidden_vis]
kept_ids = {t["id"] for t in kept}
for t in kept:
    if t.get("reference") and t["reference"] not in kept_ids:
        sys.exit(f"export-student-release: test {t['id']} shares the reference of {t['reference']}, "
                 f"which is {vis(next(d for d in dropped if d['id'] == t['reference']))}: "
                 "give both the same visibility")
needed = {reference_of(t) for t in kept} - {None}
for t in dropped:
    ref = reference_of(t)
    if ref and ref not in needed:
        remove(f"grader/references/{ref}", f"reference of {vis(t)} test {t['id']}")
    # The seeded bugs' signatures are differences from the reference: they go with it.
    remove(f"grader/references/{t['id']}.suspects.json", f"seeded-bug signatures of {vis(t)} test {t['id']}")
if dropped:
    rubric["tests"] = kept
    # One test a line, as in the staff rubric.
    head = {k: v for k, v in rubric.items() if k != "tests"}
    lines = ["{"] + [f"  {json.dumps(k, ensure_ascii=False)}: {json.dumps(v, ensure_ascii=False)}," for k, v in head.items()]
    lines.append('  "tests": [')
    lines += [f"    {json.dumps(t, ensure_ascii=False)}{',' if i + 1 < len(kept) else ''}" for i, t in enumerate(kept)]
    lines += ["  ]", "}", ""]
    with open(rubric_path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines))

# Presets that build solutions/ would fail in the release.
presets_path = os.path.join(out, "CMakePresets.json")
if os.path.exists(presets_path):
    presets = json.load(open(presets_path, encoding="utf-8"))
    staff = {p["name"] for p in presets.get("configurePresets", [])
             if "solutions" in json.dumps(p.get("cacheVariables", {}))}
    if staff:
        presets["configurePresets"] = [p for p in presets["configurePresets"] if p["name"] not in staff]
        for key in ("buildPresets", "testPresets", "packagePresets", "workflowPresets"):
            if key in presets:
                presets[key] = [p for p in presets[key] if p.get("configurePreset") not in staff]
        with open(presets_path, "w", encoding="utf-8") as f:
            json.dump(presets, f, indent=2, ensure_ascii=False)
            f.write("\n")
        left_out.append(("CMakePresets.json: " + ", ".join(sorted(staff)), "presets that build solutions/"))

# README: students get everything but the course-staff section.
readme_path = os.path.join(out, "README.md")
if os.path.exists(readme_path):
    text = open(readme_path, encoding="utf-8").read()
    new = re.sub(r"^## Course staff\b.*?(?=^## |\Z)", "", text, flags=re.S | re.M)
    new = "\n".join(l for l in new.split("\n") if not re.match(r"\s*scripts/main\.sh\b", l))
    if new != text:
        open(readme_path, "w", encoding="utf-8").write(new)
        left_out.append(("README.md: the course-staff section", "staff instructions"))

print(f"export-student-release: {out}, from {source_desc}")
print(f"  rubric: {len(kept)} tests, {sum(t['points'] for t in kept):g} points"
      + (f"; left out {len(dropped)} {'/'.join(sorted(hidden_vis))} tests ({sum(t['points'] for t in dropped):g} points): "
         + ", ".join(t["id"] for t in dropped) if dropped else ""))
print("  left out:")
for rel, why in left_out:
    print(f"    {rel:52s} {why}")
PY
