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
# images/, files.json: where each file came from); OUT/scores.csv one line per student (score, max, tests passed, status);
# OUT/build.log the build's output. A submission that does not compile scores 0 with
# status "compile error" and its compiler messages in OUT/<student>/compile-errors.txt;
# the others are graded regardless. Build time and grading time are printed apart.
#
# Each job grades with one test at a time (cg-grade -j 1), so N jobs use N cores.
# Each submission is compiled by cg-build-submission in its own cage (it reads only its
# own staged files, the contract's headers and the system's toolchain, under a CPU, wall
# and memory limit): no submission can #include a classmate's files or the grader's, and
# one that does not compile, or stops the compiler with a limit, costs only itself.
# What only staff may see (the grader's terminal log, the hidden tests' details and
# reference images) goes to OUT/.staff/<student>/, never into OUT/<student>/.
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
# A folder name for each student's build, as CMake's string(MAKE_C_IDENTIFIER) would make it.
id_of() {
  local s="${1//[^A-Za-z0-9_]/_}"
  [[ "$s" =~ ^[0-9] ]] && s="_$s"
  printf '%s\n' "$s"
}

# 1. Build: the framework and the grader once (the submissions are built in step 2,
# each in its cage). CG_CLASS_BUILD (default build/class) is its folder; with
# CG_CLASS_PREBUILT=1 it is a build of this tree that already has the three programs (the
# test suite's own build: its class test), used as it is.
build_start="$(now)"
if [[ "${CG_CLASS_PREBUILT:-}" == 1 ]]; then
  echo "grade-class: ${#students[@]} submissions from $submissions; the programs of $build"
  for p in cg-grade cg-grade-worker cg-build-submission; do
    [[ -x "$build/bin/$p" ]] || { echo "grade-class: CG_CLASS_PREBUILT=1 but $build/bin/$p is not built" >&2; exit 1; }
  done
  : >"$out/build.log"
else
echo "grade-class: ${#students[@]} submissions from $submissions; building in $build"
cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DBUILD_TESTING=OFF -DCG_BUILD_BENCH=OFF -DCG_BUILD_VIEWER=OFF >"$out/build.log" 2>&1 ||
  { tail -30 "$out/build.log" >&2; echo "grade-class: configure failed; see $out/build.log" >&2; exit 1; }
cmake --build "$build" --target cg-grade cg-grade-worker cg-build-submission >>"$out/build.log" 2>&1 ||
  { tail -30 "$out/build.log" >&2; echo "grade-class: the grader does not build; see $out/build.log" >&2; exit 1; }
fi
grader_seconds="$(python3 -c "print(round($(now) - $build_start, 1))")"
staff="$out/.staff"
mkdir -p "$staff"
chmod 700 "$staff"

# 2. Build and grade: one job per submission.
grade_start="$(now)"
export build out only staff submissions repo
grade_one() {
  local student="$1" id dir modules
  id="$(id_of "$student")"
  dir="$out/$student"
  modules="$build/class/$id"
  rm -rf "$dir" "$staff/$student"
  mkdir -p "$dir" "$staff/$student"
  local status=0
  # Found and staged as on Gradescope (stage_submission.py: the assignments/ layout, also
  # in a subfolder or a zip; links and special files refused), then built in its cage.
  rm -rf "$modules.stage" "$modules.stage.unzipped"
  mkdir -p "$(dirname "$modules")"
  if ! timeout -k 10 300 python3 "$repo/scripts/gradescope/stage_submission.py" "$submissions/$student" "$repo" \
      "$modules.stage" "$dir/files.json" >"$staff/$student/stage.log" 2>&1; then
    echo "$student,0,,0,grader error (staging)" >"$dir/score.csv"
    return 0
  fi
  "$build/bin/cg-build-submission" --submission "$modules.stage" --out "$modules" --name "$student" \
    >"$staff/$student/build.log" 2>&1 || status=$?
  if [[ $status -eq 1 ]]; then
    cp "$modules/compile-errors.txt" "$dir/compile-errors.txt"
    echo "$student,0,,0,compile error" >"$dir/score.csv"
    return 0
  elif [[ $status -ne 0 ]]; then
    echo "$student,0,,0,grader error (build)" >"$dir/score.csv"
    return 0
  fi
  local args=(--no-colour --jobs 1 --impl "$modules/" --report-dir "$dir" --staff-report "$staff/$student/report")
  [[ -n "$only" ]] && args+=(--only "$only")
  if ! "$build/bin/cg-grade" "${args[@]}" >"$staff/$student/grade.log" 2>&1; then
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
python3 - "$n" "$jobs" "$grader_seconds" "$grade_seconds" "$compile_errors" "$out" <<'PY'
import sys
n, jobs = int(sys.argv[1]), int(sys.argv[2])
grader, grade = map(float, sys.argv[3:5])
print(f"grade-class: {n} submissions, {jobs} at a time ({sys.argv[5]} did not compile)")
print(f"  build: grader {grader:.1f} s (once)")
print(f"  each submission built in its cage and graded: {grade:.1f} s ({grade / n:.2f} s per submission, "
      f"{n / grade * 60:.1f} submissions per minute)")
print(f"  scores: {sys.argv[6]}/scores.csv; staff-only logs and hidden tests' details: {sys.argv[6]}/.staff/")
PY
