#!/usr/bin/env bash
# How often a failed image test names the right cause, measured on the seeded shading
# bugs (tests/mutants/mutants.json, those with a "cause"):
#   1. on the signatures (`cg-grade bless-suspects --dry-run --evaluate`): each bug's
#      difference against
#        self          the signatures of its own test (its own among them: trivial),
#        leave-one-out its own signature removed (right: silence, or a same-cause twin),
#        cross-path    only the other path's signatures (GL explained by software),
#        as graded     both paths' signatures, its own removed;
#   2. end to end: each bug graded on the image tests its entry lists in "fails" (those
#      with signatures), counting the messages whose "looks like:" names its cause,
#      another cause, or none.
#
#   bench/image_causes.sh [BUILD] [--skip-signatures] [--jobs N]
#
# BUILD: a build folder with cg-grade and the seeded bugs' modules (default build/dev;
# the modules are built first). Takes about 10 minutes on a loaded 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
build="build/dev"
signatures=1
jobs=2
while [[ $# -gt 0 ]]; do
  case "$1" in
    --skip-signatures) signatures=0; shift ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) build="$1"; shift ;;
  esac
done
mutants=tests/mutants/mutants.json
targets=$(python3 -c "
import json
print(' '.join('cg_course_mutant_' + m['name'] for m in json.load(open('$mutants'))['mutants'] if 'cause' in m))")
cmake --build "$build" -j"$jobs" --target cg-grade cg-grade-worker $targets >/dev/null

if [[ $signatures == 1 ]]; then
  echo "== 1. on the signatures"
  "$build/bin/cg-grade" -j"$jobs" bless-suspects --dry-run --evaluate | grep -v '^  made\|^  skipped'
fi

echo "== 2. end to end: the seeded bugs graded on the image tests they fail"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$build" "$mutants" "$tmp" "$jobs" <<'EOF'
import json, os, subprocess, sys
build, mutants, tmp, jobs = sys.argv[1:]
right = wrong = silent = skipped = 0
lines = []
for m in json.load(open(mutants))["mutants"]:
    if "cause" not in m:
        continue
    # The image tests with signatures (hidden tests have none: they would stay silent).
    images = [t for t in m["fails"] if os.path.exists(f"grader/references/{t}.suspects.json")]
    skipped += sum(1 for t in m["fails"] if t.startswith("A3.") and t not in images)
    if not images:
        continue
    staff = f"{tmp}/{m['name']}-staff"
    subprocess.run([f"{build}/bin/cg-grade", "--no-colour", "-j", jobs, "--impl", "mutant_" + m["name"],
                    "--only", ",".join(images), "--report-dir", f"{tmp}/{m['name']}", "--staff-report", staff],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    try:
        results = {t["extra_data"]["id"]: t for t in json.load(open(f"{staff}/results.json"))["tests"]}
    except (OSError, ValueError):
        lines.append(f"  {m['name']}: no results")
        continue
    for test in images:
        out = results.get(test, {}).get("output", "")
        named = [l.split("looks like: ", 1)[1] for l in out.splitlines() if "looks like: " in l]
        if not named:
            silent += 1
            lines.append(f"  silent  {test:32} {m['name']}")
        elif named[0].startswith(m["cause"] + " ("):
            right += 1
            lines.append(f"  right   {test:32} {m['name']}")
        else:
            wrong += 1
            lines.append(f"  WRONG   {test:32} {m['name']}: {named[0]}")
total = right + wrong + silent
print("\n".join(lines))
pct = lambda k: f"{100.0 * k / total:.0f}%" if total else "-"
print(f"end to end: {total} (bug, image test) pairs; its cause named {right} ({pct(right)}), "
      f"another cause named {wrong} ({pct(wrong)}), silent {silent} ({pct(silent)}); "
      f"{skipped} pairs on tests without signatures (not visible) left out")
EOF
