#!/usr/bin/env bash
# Grades a class locally: one job per submission, run by xargs -P, against one build of
# the framework and the grader. Each subfolder of SUBMISSIONS is one student's
# submission in the assignments/ layout (only the files of assignments/student-files.txt
# are taken; a missing one is the stub).
#
#   scripts/grade-class.sh SUBMISSIONS OUT              all cores
#   scripts/grade-class.sh SUBMISSIONS OUT -j 4         4 submissions at a time
#   scripts/grade-class.sh SUBMISSIONS OUT --only A2    some tests only
#
# OUT/<student>/ gets that student's report (results.json, junit.xml, index.html,
# images/); OUT/scores.csv one line per student (score, max, tests passed, status);
# OUT/build.log the build's output. A submission that does not compile scores 0 with
# status "compile error" and its compiler messages in OUT/<student>/compile-errors.txt;
# the others are graded regardless. Build time and grading time are printed apart.
#
# Each job grades with one test at a time (cg-grade -j 1), so N jobs use N cores.
# On Gradescope or GitHub Classroom the engine runs one job per submission itself
# (scripts/gradescope/, .github/workflows/classroom.yml); this is the same locally.
set -euo pipefail

usage() { sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[[ $# -ge 2 ]] || usage
submissions="$(cd "$1" && pwd)"
out="$2"
shift 2
jobs="$(nproc)"
only=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -j) jobs="${2:?-j needs a number}"; shift 2 ;;
    --only) only="${2:?--only needs test ids}"; shift 2 ;;
    *) usage ;;
  esac
done
repo="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
build="${CG_CLASS_BUILD:-$repo/build/class}"

students=()
for d in "$submissions"/*/; do
  [[ -d "$d" ]] && students+=("$(basename "$d")")
done
[[ ${#students[@]} -gt 0 ]] || { echo "grade-class: no submission folders in $submissions" >&2; exit 1; }
now() { date +%s.%N; }
# The module's name, as CMake's string(MAKE_C_IDENTIFIER) makes it from the folder's.
id_of() { python3 -c 'import re,sys; s=re.sub(r"[^A-Za-z0-9_]", "_", sys.argv[1]); print("_" + s if s[:1].isdigit() else s)' "$1"; }

# 1. Build: the framework and grader once, then every submission's module (-k 0: one
# that does not compile stops nothing else).
build_start="$(now)"
echo "grade-class: ${#students[@]} submissions from $submissions; building in $build"
cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCG_CLASS_DIR="$submissions" \
  -DBUILD_TESTING=OFF -DCG_BUILD_BENCH=OFF -DCG_BUILD_VIEWER=OFF >"$out/build.log" 2>&1 ||
  { tail -30 "$out/build.log" >&2; echo "grade-class: configure failed; see $out/build.log" >&2; exit 1; }
cmake --build "$build" --target cg-grade cg-grade-worker >>"$out/build.log" 2>&1 ||
  { tail -30 "$out/build.log" >&2; echo "grade-class: the grader does not build; see $out/build.log" >&2; exit 1; }
grader_seconds="$(python3 -c "print(round($(now) - $build_start, 1))")"
modules_start="$(now)"
# A module from an earlier run must not stand in for one that no longer compiles.
for s in "${students[@]}"; do rm -f "$build/lib/libcg_course_class_$(id_of "$s").so"; done
cmake --build "$build" --target cg_class_modules -- -k 0 >>"$out/build.log" 2>&1 || true
modules_seconds="$(python3 -c "print(round($(now) - $modules_start, 1))")"

# 2. Grade: one job per submission.
grade_start="$(now)"
export build out only
grade_one() {
  local student="$1" id dir
  id="$(id_of "$student")"
  dir="$out/$student"
  rm -rf "$dir"
  mkdir -p "$dir"
  if [[ ! -f "$build/lib/libcg_course_class_$id.so" ]]; then
    # The compiler's messages for this module alone (fails fast: the rest is built).
    cmake --build "$build" --target "cg_course_class_$id" >"$dir/compile-errors.txt" 2>&1 || true
    echo "$student,0,,0,compile error" >"$dir/score.csv"
    return 0
  fi
  local args=(--no-colour --jobs 1 --impl "class_$id" --report-dir "$dir")
  [[ -n "$only" ]] && args+=(--only "$only")
  if ! "$build/bin/cg-grade" "${args[@]}" >"$dir/grade.log" 2>&1; then
    echo "$student,0,,0,grader error" >"$dir/score.csv"
    return 0
  fi
  python3 - "$dir/results.json" "$student" >"$dir/score.csv" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
tests = r["tests"]
top = sum(t["max_score"] for t in tests)
passed = sum(1 for t in tests if t["status"] == "passed")
print(f"{sys.argv[2]},{r['score']:g},{top:g},{passed}/{len(tests)},graded")
PY
}
export -f id_of grade_one
printf '%s\0' "${students[@]}" | xargs -0 -n 1 -P "$jobs" bash -c 'grade_one "$0"'
grade_seconds="$(python3 -c "print(round($(now) - $grade_start, 1))")"

echo "student,score,max_score,tests_passed,status" >"$out/scores.csv"
for s in "${students[@]}"; do cat "$out/$s/score.csv"; done >>"$out/scores.csv"
n=${#students[@]}
compile_errors="$(grep -c ',compile error$' "$out/scores.csv" || true)"
python3 - "$n" "$jobs" "$grader_seconds" "$modules_seconds" "$grade_seconds" "$compile_errors" "$out" <<'PY'
import sys
n, jobs = int(sys.argv[1]), int(sys.argv[2])
grader, modules, grade = map(float, sys.argv[3:6])
print(f"grade-class: {n} submissions, {jobs} at a time ({sys.argv[6]} did not compile)")
print(f"  build: grader {grader:.1f} s (once), submissions' modules {modules:.1f} s ({modules / n:.2f} s each)")
print(f"  grading: {grade:.1f} s ({grade / n:.2f} s per submission, {n / grade * 60:.1f} submissions per minute)")
print(f"  scores: {sys.argv[7]}/scores.csv")
PY
