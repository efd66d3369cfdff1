#!/usr/bin/env bash
# Grades a class locally: one job per submission, run by xargs -P, against one build of
# the framework and the grader. Each subfolder of SUBMISSIONS is one student's
# submission in the assignments/ layout (only the files of assignments/student-files.txt
# are taken; a missing one is the stub).
#
#   scripts/grade-class.sh SUBMISSIONS OUT              all cores
#   scripts/grade-class.sh SUBMISSIONS OUT -j 4         4 submissions at a time
#   scripts/grade-class.sh SUBMISSIONS OUT --only A2    some tests only
#   scripts/grade-class.sh SUBMISSIONS OUT --fresh      regrade every student
#
# Run again on the same OUT, it resumes: a student whose report is finished and whose
# staged files (and the grader, and --only) are unchanged is not graded again.
# OUT/<student>/ gets that student's report (results.json, junit.xml, index.html,
# images/, files.json: where each file came from); OUT/scores.csv one line per student (score, max, tests passed, status);
# OUT/build.log the build's output. A submission that does not compile scores 0 with
# status "compile error" and its compiler messages in OUT/<student>/compile-errors.txt;
# the others are graded regardless. Build time and grading time are printed apart.
#
# Progress: a line per finished student ([k/n] student score status, its time; elapsed,
# ETA), plain lines whatever the output is, so a CI log reads as a terminal does.
# Resume: each student is graded into OUT/.tmp/ and renamed into OUT/<student>/ only
# when done, with OUT/<student>/.inputs.sha256 (a hash of the staged files, files.json,
# the three programs and --only) written last; a folder without it (an interrupted job,
# a grader error) is graded again. Ctrl-C or SIGTERM stops every job and keeps the
# finished students; the same command resumes.
#
# Each job grades with one test at a time (cg-grade -j 1), so N jobs use N cores: its
# build and its grading run one after the other, each one process (llvmpipe's threads
# aside), and the summary's CPU line says how many cores the jobs kept busy.
# Each submission is compiled by cg-build-submission in its own cage (it reads only its
# own staged files, the contract's headers and the system's toolchain, under a CPU, wall
# and memory limit): no submission can #include a classmate's files or the grader's, and
# one that does not compile, or stops the compiler with a limit, costs only itself.
# What only staff may see (the grader's terminal log, the hidden tests' details and
# reference images) goes to OUT/.staff/<student>/, never into OUT/<student>/.
# On Gradescope or GitHub Classroom the engine runs one job per submission itself
# (scripts/gradescope/, .github/workflows/classroom.yml); this is the same locally.
set -euo pipefail

usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[[ $# -ge 2 ]] || usage
submissions="$(cd "$1" && pwd)"
out="$2"
shift 2
jobs="$(nproc)"
only=""
fresh=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    -j) jobs="${2:?-j needs a number}"; shift 2 ;;
    --only) only="${2:?--only needs test ids}"; shift 2 ;;
    --fresh) fresh=1; shift ;;
    *) usage ;;
  esac
done
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || usage
repo="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
build="${CG_CLASS_BUILD:-$repo/build/class}"
# One run per OUT at a time: two would grade into, and rename over, the same folders.
exec 9>"$out/.lock"
flock -w 10 9 || { echo "grade-class: another grade-class.sh is grading into $out" >&2; exit 1; }

students=()
for d in "$submissions"/*/; do
  [[ -d "$d" ]] && students+=("$(basename "$d")")
done
[[ ${#students[@]} -gt 0 ]] || { echo "grade-class: no submission folders in $submissions" >&2; exit 1; }
now() { date +%s.%N; }
# Microseconds, and the seconds since such a time, in the shell itself: a python3 start
# per figure costs seconds on a loaded machine.
usec() { printf '%s\n' "${EPOCHREALTIME/./}"; }
since() { local d=$(( ${EPOCHREALTIME/./} - $1 )); printf '%d.%02d\n' $((d / 1000000)) $((d % 1000000 / 10000)); }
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
tmp="$out/.tmp"
mkdir -p "$staff"
chmod 700 "$staff"
# What an interrupted run left half done: never a finished report, so graded again.
rm -rf "$tmp"
mkdir -m 700 "$tmp"
# The grader's part of each student's input hash: a rebuilt grader (new tests, new
# references) or another --only regrades everyone.
grader_key="$(cd "$build/bin" && sha256sum cg-grade cg-grade-worker cg-build-submission | sha256sum | cut -c1-64) only=$only"
export build out only staff submissions repo tmp grader_key

# Stages a student's submission (as on Gradescope: stage_submission.py, the
# assignments/ layout, also in a subfolder or a zip; links and special files refused)
# into the build's STAGE folder, files.json into REPORT_DIR, and prints the input hash.
stage_and_hash() {
  local student="$1" stage="$2" report_dir="$3" log="$4"
  rm -rf "$stage" "$stage.unzipped"
  mkdir -p "$(dirname "$stage")"
  # --foreground: timeout stays in the job's process group, so a Ctrl-C stops it too.
  timeout --foreground -k 10 300 python3 "$repo/scripts/gradescope/stage_submission.py" "$submissions/$student" \
    "$repo" "$stage" "$report_dir/files.json" >"$log" 2>&1 || return 1
  { (cd "$stage" && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum)
    cat "$report_dir/files.json"
    printf '%s\n' "$grader_key"; } | sha256sum | cut -c1-64
}

# Prints the student's name when their finished report is out of date.
check_one() {
  local student="$1" id check hash
  id="$(id_of "$student")"
  check="$tmp/$student.check"
  mkdir -p "$check"
  hash="$(stage_and_hash "$student" "$build/class/$id.stage" "$check" "$check/stage.log")" || hash=none
  [[ "$hash" == "$(cat "$out/$student/.inputs.sha256")" ]] || printf '%s\n' "$student"
  rm -rf "$check"
}

# Grades one student into $tmp, then renames the report (and the staff folder) into
# place; prints one line for the progress: student, seconds (all, compile, grade), the
# score.csv line.
grade_one() {
  local student="$1" id dir sdir modules start compile_s=0 grade_s=0 t hash=""
  start="$(usec)"
  id="$(id_of "$student")"
  dir="$tmp/$student"
  sdir="$tmp/$student.staff"
  modules="$build/class/$id"
  mkdir -p "$dir" "$sdir"
  local status=0
  if ! hash="$(stage_and_hash "$student" "$modules.stage" "$dir" "$sdir/stage.log")"; then
    hash=""
    echo "$student,0,,0,grader error (staging)" >"$dir/score.csv"
  else
    t="$(usec)"
    "$build/bin/cg-build-submission" --submission "$modules.stage" --out "$modules" --name "$student" \
      >"$sdir/build.log" 2>&1 || status=$?
    compile_s="$(since "$t")"
    if [[ $status -eq 1 ]]; then
      cp "$modules/compile-errors.txt" "$dir/compile-errors.txt"
      echo "$student,0,,0,compile error" >"$dir/score.csv"
    elif [[ $status -ne 0 ]]; then
      hash=""
      echo "$student,0,,0,grader error (build)" >"$dir/score.csv"
    else
      local args=(--no-colour --jobs 1 --impl "$modules/" --report-dir "$dir" --staff-report "$sdir/report")
      [[ -n "$only" ]] && args+=(--only "$only")
      t="$(usec)"
      if ! "$build/bin/cg-grade" "${args[@]}" >"$sdir/grade.log" 2>&1; then
        hash=""
        echo "$student,0,,0,grader error" >"$dir/score.csv"
      else
        python3 - "$dir/results.json" "$student" >"$dir/score.csv" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
tests = r["tests"]
top = sum(t["max_score"] for t in tests)
passed = sum(1 for t in tests if t["status"] == "passed")
print(f"{sys.argv[2]},{r['score']:g},{top:g},{passed}/{len(tests)},graded")
PY
      fi
      grade_s="$(since "$t")"
    fi
  fi
  # A grader error is not the student's: no hash, so the next run grades them again.
  [[ -n "$hash" ]] && printf '%s\n' "$hash" >"$dir/.inputs.sha256"
  # The grader's log names the folders it wrote: name them where they end up.
  if [[ -f "$sdir/grade.log" ]]; then
    local text
    text="$(<"$sdir/grade.log")"
    text="${text//"/.tmp/$student.staff/"/"/.staff/$student/"}"
    printf '%s\n' "${text//"/.tmp/$student/"/"/$student/"}" >"$sdir/grade.log"
  fi
  rm -rf "$staff/$student"
  mv "$sdir" "$staff/$student"
  rm -rf "$out/$student"
  mv "$dir" "$out/$student"
  printf '%s\t%s\t%s\t%s\t%s\n' "$student" "$(since "$start")" \
    "$compile_s" "$grade_s" "$(cat "$out/$student/score.csv")"
}
export -f id_of usec since stage_and_hash check_one grade_one

# 2. Which students to grade: all with --fresh, else those without a finished report
# and those whose inputs changed since it was made (staged again and hashed, in parallel).
to_grade=()
if [[ $fresh == 1 ]]; then
  to_grade=("${students[@]}")
  # Unfinished until regraded, so that a run after an interrupted --fresh keeps none of
  # the old reports (each stays readable until its new one replaces it).
  for s in "${students[@]}"; do rm -f "$out/$s/.inputs.sha256"; done
  echo "grade-class: --fresh: grading all ${#students[@]}"
else
  finished=()
  for s in "${students[@]}"; do
    [[ -f "$out/$s/.inputs.sha256" ]] && finished+=("$s")
  done
  declare -A changed=()
  if [[ ${#finished[@]} -gt 0 ]]; then
    while IFS= read -r s; do changed["$s"]=1; done < <(
      printf '%s\0' "${finished[@]}" | xargs -0 -n 1 -P "$jobs" bash -c 'check_one "$0"')
  fi
  for s in "${students[@]}"; do
    if [[ ! -f "$out/$s/.inputs.sha256" || -n "${changed[$s]:-}" ]]; then to_grade+=("$s"); fi
  done
  kept=$((${#students[@]} - ${#to_grade[@]}))
  if [[ ${#finished[@]} -gt 0 ]]; then
    echo "grade-class: resuming: $kept of ${#students[@]} already graded (unchanged), ${#to_grade[@]} to grade"
  fi
fi

# 3. Build and grade: one job per submission, in a process group of its own (set -m)
# so that Ctrl-C or SIGTERM stops all of them at once; the reader prints a line per
# finished student.
n_grade=${#to_grade[@]}
times >"$tmp/times.before"
grade_start="$(now)"
export n_grade jobs grade_start
progress() {
  python3 -u -c '
import os, sys, time
n, jobs, start = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
def hms(s):
    s = int(round(s))
    return f"{s // 3600}h{s % 3600 // 60:02d}m" if s >= 3600 else f"{s // 60}m{s % 60:02d}s" if s >= 60 else f"{s}s"
done, total = 0, 0.0
for line in sys.stdin:
    student, seconds, compile_s, grade_s, csv = line.rstrip("\n").split("\t", 4)
    done += 1
    total += float(seconds)
    _, score, top, _, status = csv.rsplit(",", 4)
    score = score + "/" + top if top else score
    left = n - done
    # The mean time of a submission so far, times the rounds of `jobs` at once still to go.
    eta = total / done * -(-left // jobs)
    print(f"[{done}/{n}] {student} {score} {status}, {float(seconds):.1f} s "
          f"(compile {float(compile_s):.1f} s, grade {float(grade_s):.1f} s); elapsed {hms(time.time() - start)}"
          + (f", ETA {hms(eta)}" if left else ""))
' "$n_grade" "$jobs" "$grade_start"
}
interrupted=""
group=""
if [[ $n_grade -gt 0 ]]; then
  stop() { interrupted="${interrupted:-$1}"; [[ -z "$group" ]] || kill -TERM -- "-$group" 2>/dev/null || true; }
  trap 'stop 130' INT
  trap 'stop 143' TERM
  set -m
  ( printf '%s\0' "${to_grade[@]}" | xargs -0 -n 1 -P "$jobs" bash -c 'grade_one "$0"' | progress ) &
  group=$!
  set +m
  [[ -z "$interrupted" ]] || stop "$interrupted"
  # wait returns early when a trapped signal arrives; wait again until the group is gone.
  while :; do
    rc=0
    wait "$group" || rc=$?
    kill -0 "$group" 2>/dev/null || break
  done
  trap - INT TERM
fi
grade_seconds="$(python3 -c "print(round($(now) - $grade_start, 1))")"
times >"$tmp/times.after"
times_before="$(tail -1 "$tmp/times.before")"
times_after="$(tail -1 "$tmp/times.after")"
rm -rf "$tmp"

if [[ -n "$interrupted" ]]; then
  done_now=0
  for s in "${students[@]}"; do [[ -f "$out/$s/.inputs.sha256" ]] && done_now=$((done_now + 1)); done
  echo "grade-class: interrupted: $done_now of ${#students[@]} students have a finished report in $out." >&2
  echo "grade-class: to resume, run the same command again (only the others are graded; --fresh regrades all)." >&2
  exit "$interrupted"
fi
[[ ${rc:-0} -eq 0 ]] || { echo "grade-class: a grading job failed (exit $rc)" >&2; exit 1; }

echo "student,score,max_score,tests_passed,status" >"$out/scores.csv"
for s in "${students[@]}"; do cat "$out/$s/score.csv"; done >>"$out/scores.csv"
n=${#students[@]}
compile_errors="$(grep -c ',compile error$' "$out/scores.csv" || true)"
python3 - "$n" "$jobs" "$grader_seconds" "$grade_seconds" "$compile_errors" "$out" "$n_grade" \
  "$times_before" "$times_after" <<'PY'
import re, sys
n, jobs = int(sys.argv[1]), int(sys.argv[2])
grader, grade = map(float, sys.argv[3:5])
graded = int(sys.argv[7])
def cpu(times):  # the children's user and system time, as bash's `times` prints them
    return sum(int(m) * 60 + float(s) for m, s in re.findall(r"(\d+)m([\d.]+)s", times))
busy = cpu(sys.argv[9]) - cpu(sys.argv[8])
print(f"grade-class: {n} submissions, {jobs} at a time ({sys.argv[5]} did not compile)")
print(f"  build: grader {grader:.1f} s (once)")
if graded:
    print(f"  each submission built in its cage and graded: {grade:.1f} s for {graded} "
          f"({grade / graded:.2f} s per submission, {graded / grade * 60:.1f} submissions per minute)")
    print(f"  CPU: {busy:.1f} s user+system over {grade:.1f} s, {busy / grade:.2f} cores busy on average, "
          f"{jobs} jobs at a time")
if graded < n:
    print(f"  {n - graded} unchanged since their finished report, not graded again")
print(f"  scores: {sys.argv[6]}/scores.csv; staff-only logs and hidden tests' details: {sys.argv[6]}/.staff/")
PY
