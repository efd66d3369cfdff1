#!/usr/bin/env bash
# Class-scale grading: a batch of N (default 50) submissions, graded by
# scripts/grade-class.sh, with the grader's build (once) apart from the class's time.
# Prints submissions per minute against the issue's target (at least 30 a minute on 2
# cores) and the mean split of a submission between its build (cg-build-submission, in
# its cage) and its grading (cg-grade), from grade-class.sh's line per student.
#
#   bench/class_batch.sh                          50 submissions, all cores
#   bench/class_batch.sh 20 -j 2                  20 submissions, 2 at a time
#   bench/class_batch.sh 20 --build build/dev     the programs of that build (no build here)
#   bench/class_batch.sh 20 --build B --before A  A's programs, then B's, the same class
#   bench/class_batch.sh 20 --resume              then the same command again, nothing changed
#
# Without --build, the grader is built once (Release) in CG_BENCH_DIR/build, outside the
# time. The other arguments go to grade-class.sh.
# The class: copies of solutions/ (full marks), each seeded bug of tests/mutants applied
# to solutions/ (a few points lost each), untouched stubs (0), and submissions that do
# not compile (0, "compile error"), in that rotation. Needs solutions/ (a staff tree).
set -euo pipefail
n=50
if [[ $# -gt 0 && "$1" =~ ^[0-9]+$ ]]; then n="$1"; shift; fi
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="${CG_BENCH_DIR:-$repo/build/class-bench}"
build=""
before=""
resume=""
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$(cd "$2" && pwd)"; shift 2 ;;
    --before) before="$(cd "$2" && pwd)"; shift 2 ;;
    --resume) resume=1; shift ;;
    *) args+=("$1"); shift ;;
  esac
done
rm -rf "$work/submissions" "$work"/out* "$work"/*-resume
mkdir -p "$work/submissions"

python3 - "$repo" "$work/submissions" "$n" <<'PY'
import json, os, shutil, sys
repo, dest, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
files = [l.strip() for l in open(os.path.join(repo, "assignments/student-files.txt"))
         if l.strip() and not l.startswith("#")]
mutants = json.load(open(os.path.join(repo, "tests/mutants/mutants.json")))["mutants"]
def solution_copy(folder):
    for f in files:
        os.makedirs(os.path.dirname(os.path.join(folder, f)), exist_ok=True)
        shutil.copyfile(os.path.join(repo, "solutions", f), os.path.join(folder, f))
kinds = {"solution": 0, "mutant": 0, "stubs": 0, "compile error": 0}
for i in range(n):
    folder = os.path.join(dest, f"student_{i + 1:03d}")
    os.makedirs(folder)
    slot = i % 10
    if slot < 3:
        solution_copy(folder); kinds["solution"] += 1
    elif slot < 8:
        solution_copy(folder)
        m = mutants[(i * 7) % len(mutants)]
        for e in m.get("edits", [m]):
            path = os.path.join(folder, e["file"])
            text = open(path).read()
            assert text.count(e["find"]) == 1, (m["name"], e["file"])
            open(path, "w").write(text.replace(e["find"], e["replace"]))
        kinds["mutant"] += 1
    elif slot == 8:
        kinds["stubs"] += 1  # an empty folder: every file is the stub
    else:
        solution_copy(folder)
        path = os.path.join(folder, "a2_brdf/brdf.cpp")
        open(path, "a").write("\nthis line does not compile\n")
        kinds["compile error"] += 1
print("class_batch: " + ", ".join(f"{v} {k}" for k, v in kinds.items()))
PY

if [[ -z "$build" ]]; then
  # The grader as grade-class.sh builds it, once, outside the class's time.
  build="$work/build"
  start="$(date +%s.%N)"
  cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DBUILD_TESTING=OFF -DCG_BUILD_BENCH=OFF -DCG_BUILD_VIEWER=OFF >"$work/build.log" 2>&1 &&
    cmake --build "$build" --target cg-grade cg-grade-worker cg-build-submission >>"$work/build.log" 2>&1 ||
    { tail -30 "$work/build.log" >&2; echo "class_batch: the grader does not build; see $work/build.log" >&2; exit 1; }
  python3 -c "import sys, time; print(f'class_batch: the grader built in {time.time() - float(sys.argv[1]):.1f} s (once, not counted)')" "$start"
fi

# One class with one build's programs: its log, scores.csv and wall time.
grade_class() {  # grade_class SIDE BUILD
  local start
  start="$(date +%s.%N)"
  CG_CLASS_PREBUILT=1 CG_CLASS_BUILD="$2" "$repo/scripts/grade-class.sh" "$work/submissions" "$work/out-$1" \
    ${args[@]+"${args[@]}"} | tee "$work/log-$1"
  python3 -c "import sys, time; print(f'{time.time() - float(sys.argv[1]):.3f}')" "$start" >"$work/seconds-$1"
}
[[ -n "$before" ]] && grade_class before "$before"
grade_class after "$build"
if [[ -n "$resume" ]]; then
  # What a resume costs when nothing changed: every student staged and hashed, none graded.
  start="$(date +%s.%N)"
  CG_CLASS_PREBUILT=1 CG_CLASS_BUILD="$build" "$repo/scripts/grade-class.sh" "$work/submissions" "$work/out-after" \
    ${args[@]+"${args[@]}"} >"$work/log-resume"
  python3 -c "import sys, time; print(f'{time.time() - float(sys.argv[1]):.3f}')" "$start" >"$work/seconds-resume"
fi

python3 - "$work" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" ${before:+before} after <<'PY'
import csv, os, re, statistics, sys
work, cores, load, sides = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4:]
print(f"class_batch: on {cores} cores, load average {load} at the end")
for side in sides:
    rows = list(csv.DictReader(open(os.path.join(work, f"out-{side}", "scores.csv"))))
    seconds = float(open(os.path.join(work, f"seconds-{side}")).read())
    per_minute = len(rows) / seconds * 60
    verdict = "met" if per_minute >= 30 else "NOT met"
    print(f"  {side}: {len(rows)} submissions in {seconds:.1f} s: {per_minute:.1f} submissions per minute "
          f"(target: at least 30 a minute on 2 cores: {verdict}"
          + ("" if cores == 2 else f"; this machine has {cores} cores") + ")")
    # grade-class.sh's line per student: "... (compile X s, grade Y s) ...".
    split = [tuple(map(float, m.groups())) for m in
             re.finditer(r"compile ([\d.]+) s, grade ([\d.]+) s", open(os.path.join(work, f"log-{side}")).read())]
    if split:
        built = [c for c, g in split if c > 0]
        graded = [g for c, g in split if g > 0]
        print(f"    per submission, mean: build {statistics.mean(built) if built else 0:.2f} s "
              f"({len(built)} built), grading {statistics.mean(graded) if graded else 0:.2f} s ({len(graded)} graded)")
    else:
        print("    per submission: this grade-class.sh prints no build and grading split")
    by = {}
    for r in rows:
        by.setdefault(r["status"], []).append(float(r["score"]))
    for status, scores in sorted(by.items()):
        print(f"    {status:14s} {len(scores):3d} submissions, scores {min(scores):g} to {max(scores):g}")
if os.path.exists(os.path.join(work, "seconds-resume")):
    log = open(os.path.join(work, "log-resume")).read()
    line = re.search(r"resuming: [^\n]*", log)
    print(f"  resume, nothing changed: {float(open(os.path.join(work, 'seconds-resume')).read()):.1f} s "
          f"({line.group(0) if line else 'no resuming line: ' + log.strip().splitlines()[-1]})")
PY
