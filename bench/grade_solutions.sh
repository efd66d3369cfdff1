#!/usr/bin/env bash
# A full grading of the solutions (cg-grade --impl solution, every test), timed idle and
# 4x oversubscribed: wall time, and CPU time (user + system of cg-grade and every worker
# it waited for). The load is K busy loops per core (bash `while :; do :; done`, which
# never sleeps: the worst neighbour a grading gets, as on a shared CI runner or beside a
# class batch). With --before OLD, an older build's cg-grade is graded alternately with
# this one in the same run, so that both see the same machine; --before per-test grades
# this build with --worker-per-test as "before" (a worker started for each test, as
# before the persistent workers of grader/src/worker/pool.h).
#
#   bench/grade_solutions.sh [BUILD] [--rounds N] [--load K] [--jobs J] [--before OLD] [--no-load]
#                            [--only IDS]
#
# BUILD: a build folder with cg-grade and the solution's module (default build/dev);
# N rounds each (default 3), K = 4, J = cg-grade's default (all cores). Prints each run,
# then the medians against the issue's target: under 2 s wall idle on 2 cores. Exits 1
# if a run lost a point (the timing itself is never a failure: machines differ). --only:
# some tests only (a quick run; the target is for all of them).
set -euo pipefail
cd "$(dirname "$0")/.."
build="build/dev"
rounds=3
load=4
jobs=""
before=""
only=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --load) load="$2"; shift 2 ;;
    --no-load) load=0; shift ;;
    --jobs) jobs="$2"; shift 2 ;;
    --before) before="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) build="$1"; shift ;;
  esac
done
for b in "$build" ${before:+"$before"}; do
  [[ "$b" == per-test ]] && continue
  [[ -x "$b/bin/cg-grade" ]] || { echo "grade_solutions: $b/bin/cg-grade is missing; build first" >&2; exit 2; }
done
exec python3 - "$build" "$before" "$rounds" "$load" "$jobs" "$only" <<'PY'
import json, os, statistics, subprocess, sys, tempfile, time
build, before, rounds, load, jobs, only = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5], sys.argv[6]
cores = os.cpu_count() or 1
work = tempfile.mkdtemp(prefix="grade-solutions-")
sides = [("before", before), ("after", build)] if before else [("after", build)]

def grade(side, folder, tag):
    """One full grading: (wall s, CPU s, score, top)."""
    report = os.path.join(work, f"{side}-{tag}")
    perTest = folder == "per-test"
    args = [os.path.join(build if perTest else folder, "bin/cg-grade"), "--no-colour", "--impl", "solution",
            "--report-dir", report] + (["--worker-per-test"] if perTest else [])
    if jobs:
        args += ["--jobs", jobs]
    if only:
        args += ["--only", only]
    start = time.monotonic()
    with open(report + ".log", "w") as log:
        child = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)
        # wait4: the rusage of cg-grade and of every worker it reaped, nobody else's.
        _, status, usage = os.wait4(child.pid, 0)
    wall = time.monotonic() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    try:
        r = json.load(open(os.path.join(report, "results.json")))
        score, top = r["score"], sum(t["max_score"] for t in r["tests"])
    except (OSError, ValueError, KeyError):
        score, top = 0.0, float("nan")
    return wall, usage.ru_utime + usage.ru_stime, score, top

results = {}  # (condition, side) -> [(wall, cpu)]
lost = False
def run(condition):
    global lost
    for i in range(rounds):
        for side, folder in sides:
            wall, cpu, score, top = grade(side, folder, f"{condition}-{i}")
            results.setdefault((condition, side), []).append((wall, cpu))
            ok = score == top
            lost |= not ok
            print(f"  {condition:6s} {side:6s} round {i + 1}: {wall:6.2f} s wall, {cpu:6.2f} s CPU, "
                  f"{score:g} / {top:g}{'' if ok else '  POINTS LOST: ' + os.path.join(work, side + '-' + condition + '-' + str(i)) + '.log'}",
                  flush=True)

print(f"grade_solutions: the solutions graded {rounds} times each, on {cores} cores "
      f"(load average {open('/proc/loadavg').read().split()[0]} at the start)"
      + (f"; before = {before}, after = {build}, alternating" if before else f"; {build}"), flush=True)
run("idle")
if load > 0:
    busy = [subprocess.Popen(["bash", "-c", "while :; do :; done"]) for _ in range(load * cores)]
    try:
        print(f"  ({load * cores} busy loops beside it: {load}x oversubscribed)", flush=True)
        time.sleep(1.0)  # the loops running before the first grading starts
        run("loaded")
    finally:
        for p in busy:
            p.kill()
        for p in busy:
            p.wait()

print(f"\nmedians of {rounds} (load average {open('/proc/loadavg').read().split()[0]} at the end)")
print(f"  {'':16s} {'wall s':>8s} {'CPU s':>8s}")
for (condition, side), rows in results.items():
    print(f"  {condition + ' ' + side:16s} {statistics.median(w for w, c in rows):8.2f} "
          f"{statistics.median(c for w, c in rows):8.2f}")
idle = statistics.median(w for w, c in results[("idle", "after")])
verdict = "met" if idle < 2.0 else "NOT met"
if only:
    print(f"target: not judged (--only {only}: a full grading has every test)")
else:
    print(f"target: a full grading under 2 s wall, idle, on 2 cores: {idle:.2f} s here on {cores} cores, {verdict}"
          + ("" if cores == 2 else " (this machine has another core count: compare with care)"))
if before:
    b = statistics.median(w for w, c in results[("idle", "before")])
    print(f"  idle: after / before = {idle / b:.2f}")
subprocess.run(["rm", "-rf", work])
sys.exit(1 if lost else 0)
PY
