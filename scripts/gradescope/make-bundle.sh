#!/usr/bin/env bash
# Makes the Gradescope autograder bundle: a zip with, at its root,
#   setup.sh         installs the packages, builds the grader once (with the stubs)
#   run_autograder   grades /autograder/submission into /autograder/results/results.json
#   stage_submission.py  finds the student's files in the submission (bounded unpacking)
#   course/          the grader's tree: the student release plus the hidden tests'
#                    rubric entries and references (never solutions/)
#   autograder.conf  only with --only: the tests this Gradescope assignment grades
#
#   scripts/gradescope/make-bundle.sh OUT.zip               from HEAD
#   scripts/gradescope/make-bundle.sh OUT.zip --rev v1.2    from another commit
#   scripts/gradescope/make-bundle.sh OUT.zip --worktree    from the working tree (to try it)
#   scripts/gradescope/make-bundle.sh A1.zip --only A1      one bundle per Gradescope assignment
#   scripts/gradescope/make-bundle.sh OUT.zip --dir DIR     also leave the unpacked bundle in DIR
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
out=""
only=""
keep_dir=""
export_args=(--keep-hidden)
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rev) export_args+=(--rev "${2:?--rev needs a commit}"); shift 2 ;;
    --worktree) export_args+=(--worktree); shift ;;
    --only) only="${2:?--only needs test ids}"; shift 2 ;;
    --dir) keep_dir="${2:?--dir needs a folder}"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "make-bundle: unknown option $1" >&2; exit 2 ;;
    *) [[ -z "$out" ]] || { echo "make-bundle: one OUT.zip only" >&2; exit 2; }; out="$1"; shift ;;
  esac
done
[[ "$out" == *.zip ]] || { echo "usage: make-bundle.sh OUT.zip [--rev REV | --worktree] [--only IDS] [--dir DIR]" >&2; exit 2; }
mkdir -p "$(dirname "$out")"
out="$(cd "$(dirname "$out")" && pwd)/$(basename "$out")"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$repo/scripts/export-student-release.sh" "${export_args[@]}" "$work/course"
cp "$here/setup.sh" "$here/run_autograder" "$here/stage_submission.py" "$work/"
chmod 755 "$work/setup.sh" "$work/run_autograder" "$work/stage_submission.py"
if [[ -n "$only" ]]; then
  # The caller's CG_GRADE_ONLY, if any, still wins (tests, regrading one test).
  printf 'CG_GRADE_ONLY="${CG_GRADE_ONLY-%s}"\n' "$only" >"$work/autograder.conf"
fi
if [[ -e "$work/course/solutions" ]]; then
  echo "make-bundle: solutions/ must not be in the bundle" >&2
  exit 1
fi

# Zip with python3 (no zip program needed); file modes are kept, so run_autograder
# stays executable.
rm -f "$out"
python3 - "$work" "$out" <<'PY'
import os, sys, zipfile
work, out = sys.argv[1], sys.argv[2]
count = 0
with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
    for dirpath, dirnames, filenames in os.walk(work):
        dirnames.sort()
        for name in sorted(filenames):
            path = os.path.join(dirpath, name)
            if os.path.islink(path):
                continue
            z.write(path, os.path.relpath(path, work))
            count += 1
print(f"make-bundle: {out}: {count} files, {os.path.getsize(out) / 1e6:.1f} MB")
PY
if [[ -n "$keep_dir" ]]; then
  mkdir -p "$keep_dir"
  cp -a "$work/." "$keep_dir/"
fi
python3 - "$work/course/grader/rubric.json" "$only" <<'PY'
import fnmatch, json, sys
rubric, only = json.load(open(sys.argv[1])), sys.argv[2]
default = rubric.get("defaults", {}).get("visibility", "visible")
def chosen(t):
    if not only: return True
    pats = [p.strip() for p in only.split(",") if p.strip()]
    return any(fnmatch.fnmatch(t["id"].lower(), (p if "*" in p else p + "*").lower()) for p in pats)
tests = [t for t in rubric["tests"] if chosen(t)]
by_vis = {}
for t in tests:
    v = t.get("visibility", default)
    by_vis.setdefault(v, [0, 0.0])
    by_vis[v][0] += 1
    by_vis[v][1] += t["points"]
print(f"make-bundle: grades {len(tests)} tests, {sum(t['points'] for t in tests):g} points"
      + (f" (--only {only})" if only else "") + "; "
      + ", ".join(f"{n} {v} ({p:g} points)" for v, (n, p) in sorted(by_vis.items())))
print("make-bundle: on Gradescope: Configure Autograder, choose a Debian 12 or Ubuntu 24.04 base image, "
      "upload this zip; set the assignment's points to the total above")
PY
