#!/usr/bin/env bash
# What a test costs at fixed overhead: the solutions graded with CG_GRADE_TIMINGS
# (grader/src/worker/client.h), which records per test the parent's spawn, the sandbox's
# set-up, the worker's stage marks (exec to main, module load, GL context, shader
# compile, the test's own work, its response and exit) and the parent's comparison.
# Prints, per test kind (numeric, property, GLSL numeric and property, image GL, image
# software, fit), the mean and median fixed cost per test (everything but the test's own
# work), wall and CPU, and the mean of each part.
#
#   bench/test_cost.sh [BUILD] [--rounds N] [--jobs J] [--only IDS] [--before OLD]
#
# BUILD: a build folder with cg-grade and the solution's module (default build/dev).
# --jobs J: tests at once (default 1: each test's parts without its neighbours' load).
# --before OLD: an older build graded alternately in the same run; as it may record no
# timings, the two are compared on each test's wall time (results.json) per kind.
# CPU times: the worker's own (all its threads), the sandbox's waiter and the parent's
# thread for the test. "work" is the test's own evaluation, fit or render, less the GLSL
# compile (llvmpipe makes the machine code at the first draw: that stays in "work").
set -euo pipefail
cd "$(dirname "$0")/.."
build="build/dev"
rounds=3
jobs=1
only=""
before=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --before) before="$2"; shift 2 ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) build="$1"; shift ;;
  esac
done
for b in "$build" ${before:+"$before"}; do
  [[ -x "$b/bin/cg-grade" ]] || { echo "test_cost: $b/bin/cg-grade is missing; build first" >&2; exit 2; }
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# One grading: the timings (if this build records them) and results.json kept per round.
grade() {  # grade SIDE BUILD ROUND
  local timings="$work/timings-$1.jsonl"
  CG_GRADE_TIMINGS="$timings" "$2/bin/cg-grade" --no-colour --impl solution --jobs "$jobs" \
    --report-dir "$work/report-$1-$3" ${only:+--only "$only"} >"$work/log-$1-$3" 2>&1 ||
    { tail -20 "$work/log-$1-$3" >&2; echo "test_cost: $2/bin/cg-grade failed" >&2; exit 1; }
}
for ((round = 1; round <= rounds; ++round)); do
  [[ -n "$before" ]] && grade before "$before" "$round"
  grade after "$build" "$round"
done

python3 - "$work" "$rounds" "$jobs" "$before" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import glob, json, os, statistics, sys
work, rounds, jobs, before, cores, load = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6]
KINDS = ["numeric", "property", "glsl numeric", "glsl property", "image gl", "image software", "fit"]
PARTS = ["spawn", "parent poll", "sandbox", "exec to main", "request read", "module load", "scene load", "GL context",
         "shader compile", "work", "exit", "drain", "compare"]

def parts_of(line):
    """Wall and CPU seconds of each part of one test, summed over its worker runs."""
    wall = dict.fromkeys(PARTS, 0.0)
    cpu = dict.fromkeys(PARTS, 0.0)
    runs_wall = runs_parent_cpu = 0.0
    for run in line["runs"]:
        runs_wall += run["ended"] - run["started"]
        runs_parent_cpu += run["parent_cpu"]
        # The parent's thread in runChild: the spawn, then polling the child (its wall
        # time is the child's, counted in the parts below).
        cpu["spawn"] += run["spawn_cpu"]
        cpu["parent poll"] += run["parent_cpu"] - run["spawn_cpu"]
        wall["spawn"] += run["forked"] - run["started"]
        w = run.get("worker")
        if not w or not w.get("marks"):
            # No marks (a crash, an old worker): all of it counts as work.
            wall["work"] += run["reaped"] - run["forked"]
            cpu["work"] += run["child_cpu"]
            continue
        marks = {name: (t, c) for name, t, c in w["marks"]}
        order = [m[0] for m in w["marks"]]
        t_main, c_main = marks["main"]
        if run["exec"]:
            # A worker started for this test (one per test, or a persistent worker's
            # first): the sandbox to its exec, then the program's start to main.
            wall["sandbox"] += run["exec"] - run["forked"]
            wall["exec to main"] += t_main - run["exec"]
            cpu["exec to main"] += c_main  # the worker's CPU from its fork to main (the sandbox's share too)
            c_base = 0.0
        else:
            # A persistent worker's later test (grader/src/worker/pool.h): the hand-over,
            # from the request sent to the test's start (the cpp worker's fork, or the GL
            # worker's receive). The GL worker's CPU clock runs on from test to test.
            wall["exec to main"] += t_main - run["forked"]
            c_base = c_main
        def span(part, a, b):
            wall[part] += marks[b][0] - marks[a][0]
            cpu[part] += marks[b][1] - marks[a][1]
        span("request read", "main", "request read")
        loaded = "request read"
        if "module loaded" in marks:  # the GL worker loads no module
            span("module load", "request read", "module loaded")
            loaded = "module loaded"
        compile_wall, compile_cpu = w["shader_compile"][0], w["shader_compile"][1]
        wall["shader compile"] += compile_wall
        cpu["shader compile"] += compile_cpu
        start_of_work = loaded
        if "loading the scene" in marks:
            after = order[order.index("loading the scene") + 1]
            span("scene load", "loading the scene", after)
            start_of_work = after
            if after == "creating the GL context" and "rendering" in marks:
                span("GL context", "creating the GL context", "rendering")
                start_of_work = "rendering"
        elif "context created" in marks:
            span("GL context", loaded, "context created")
            start_of_work = "context created"
        span("work", start_of_work, "responding")
        wall["work"] -= compile_wall
        cpu["work"] -= compile_cpu
        wall["exit"] += run["reaped"] - marks["responding"][0]
        # The worker's exit, and the sandbox's waiter process (the tree's CPU less the marks').
        cpu["exit"] += max(0.0, run["child_cpu"] - (marks["responding"][1] - c_base))
        wall["drain"] += run["ended"] - run["reaped"]
    total_wall = line["ended"] - line["started"]
    wall["compare"] = total_wall - runs_wall
    cpu["compare"] = max(0.0, line["parent_cpu"] - runs_parent_cpu)
    return wall, cpu

def ms(x):
    return f"{1000 * x:7.1f}"

path = os.path.join(work, "timings-after.jsonl")
lines = [json.loads(l) for l in open(path)] if os.path.exists(path) else []
print(f"test_cost: the solutions graded {rounds} times, -j {jobs}, on {cores} cores (load average {load})")
if not lines:
    print("  this build records no timings (CG_GRADE_TIMINGS): it predates them")
else:
    by = {}
    for line in lines:
        by.setdefault(line["kind"], []).append(parts_of(line))
    print(f"\nfixed cost per test (everything but its own work), ms; {len(lines) // rounds} tests a round")
    print(f"  {'kind':15s} {'tests':>5s} {'wall mean':>9s} {'median':>7s} {'CPU mean':>9s} {'median':>7s}"
          f" {'work wall':>9s} {'work CPU':>9s}")
    total_fixed = total_work = total_fixed_cpu = 0.0
    for kind in [k for k in KINDS if k in by] + [k for k in by if k not in KINDS]:
        rows = by[kind]
        fixed = [sum(w.values()) - w["work"] for w, c in rows]
        fixed_cpu = [sum(c.values()) - c["work"] for w, c in rows]
        work_wall = [w["work"] for w, c in rows]
        work_cpu = [c["work"] for w, c in rows]
        total_fixed += sum(fixed) / rounds
        total_fixed_cpu += sum(fixed_cpu) / rounds
        total_work += sum(work_wall) / rounds
        print(f"  {kind:15s} {len(rows) // rounds:5d} {ms(statistics.mean(fixed)):>9s} {ms(statistics.median(fixed))}"
              f" {ms(statistics.mean(fixed_cpu)):>9s} {ms(statistics.median(fixed_cpu))}"
              f" {ms(statistics.mean(work_wall)):>9s} {ms(statistics.mean(work_cpu)):>9s}")
    print(f"  a round: {total_fixed:.2f} s of fixed cost ({total_fixed_cpu:.2f} s CPU) and {total_work:.2f} s of work, "
          f"wall summed over tests")
    print("\nits parts, mean per test, ms wall / ms CPU (CPU: the worker's own; the parent's thread for spawn, parent poll and compare)")
    kinds = [k for k in KINDS if k in by]
    print("  " + f"{'part':15s}" + "".join(f"{k:>17s}" for k in kinds))
    for part in PARTS:
        cells = []
        for kind in kinds:
            w = statistics.mean(r[0][part] for r in by[kind])
            c = statistics.mean(r[1][part] for r in by[kind])
            cells.append(f"{1000 * w:8.1f} /{1000 * c:6.1f}")
        print("  " + f"{part:15s}" + "".join(f"{c:>17s}" for c in cells))
    print("  spawn: pipes, environment, process group, fork; parent poll: the parent's thread while the\n"
          "  worker runs (polls, /proc samples, reads); sandbox: fork to execve (namespaces, Landlock; its\n"
          "  CPU falls in exec to main's, and its waiter's in exit's);\n"
          "  exec to main: the dynamic loader and static initializers, or in a persistent worker's later tests the\n"
          "  hand-over (the cpp worker's fork, the GL worker's receive); exit: the response written, the\n"
          "  worker's teardown and the parent noticing; drain: its pipes read to their end; compare: the\n"
          "  parent's scoring, reference loading and report images")

if before:
    # Per kind, each test's wall time as results.json gives it, before and after.
    def per_kind(side):
        kind_of = {l["id"]: l["kind"] for l in lines}
        out = {}
        for report in sorted(glob.glob(os.path.join(work, f"report-{side}-*/results.json"))):
            for t in json.load(open(report))["tests"]:
                tid = t["extra_data"]["id"]
                out.setdefault(kind_of.get(tid, "?"), []).append(t["extra_data"]["seconds"])
        return out
    b, a = per_kind("before"), per_kind("after")
    print(f"\nwall per test, ms, before ({before}) and after, alternating rounds (results.json's seconds)")
    print(f"  {'kind':15s} {'before mean':>11s} {'median':>7s} {'after mean':>11s} {'median':>7s}")
    for kind in [k for k in KINDS if k in a or k in b]:
        bb, aa = b.get(kind, [0]), a.get(kind, [0])
        print(f"  {kind:15s} {ms(statistics.mean(bb)):>11s} {ms(statistics.median(bb))} "
              f"{ms(statistics.mean(aa)):>11s} {ms(statistics.median(aa))}")
PY
