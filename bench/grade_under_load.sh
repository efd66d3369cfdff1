#!/usr/bin/env bash
# Grading on a loaded machine: the solutions graded while LOAD busy processes per core
# run beside them (a class batch, a shared CI runner) must score full marks every time,
# and an endless loop must still end within its bound. The time limits are CPU time of
# each test's worker, which the load does not shorten; the wall clock is only a
# backstop (grader/src/worker/client.h).
#
#   bench/grade_under_load.sh [BUILD] [--runs N] [--load K] [--jobs J]
#
# BUILD: a build folder with cg-grade and the solution's module (default build/dev).
# Prints, per run, the score and the wall time, idle first and then under K×cores busy
# loops (default K = 4, N = 5 runs); then the endless loop's time against its bound.
# Exits 1 if a loaded run lost a point or the loop overran its bound. CTest runs it as
# "load: full marks under 4x load" (label load: `ctest --preset load`).
set -euo pipefail
cd "$(dirname "$0")/.."
build="build/dev"
runs=5
load=4
jobs="$(nproc)"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --load) load="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) build="$1"; shift ;;
  esac
done
grade="$build/bin/cg-grade"
[[ -x "$grade" ]] || { echo "grade_under_load: $grade is missing; build first" >&2; exit 2; }
out="$(mktemp -d)"
busy=()
stop_load() {
  for pid in "${busy[@]}"; do kill "$pid" 2>/dev/null || true; done
  busy=()
}
trap 'stop_load; rm -rf "$out"' EXIT

# One grading: "score max seconds".
grade_once() {
  local report="$out/report-$1" start end
  start="$(date +%s.%N)"
  "$grade" --no-colour --impl "$2" --jobs "$jobs" --report-dir "$report" ${3:+--only "$3"} ${4:+--timeout-scale "$4"} \
    >"$out/log-$1" 2>&1 || true
  end="$(date +%s.%N)"
  python3 - "$report/results.json" "$start" "$end" <<'PY'
import json, sys
try:
    r = json.load(open(sys.argv[1]))
    top = sum(t["max_score"] for t in r["tests"])
    print(f"{r['score']:g} {top:g} {float(sys.argv[3]) - float(sys.argv[2]):.1f}")
except Exception:
    print(f"0 ? {float(sys.argv[3]) - float(sys.argv[2]):.1f}")
PY
}

cores="$(nproc)"
echo "grade_under_load: $runs runs of the solutions, idle and with $((load * cores)) busy loops on $cores cores, -j $jobs"
read -r score top seconds < <(grade_once idle solution)
printf '  %-14s %7s / %-7s %6s s\n' "idle" "$score" "$top" "$seconds"
idle_seconds="$seconds"

for ((i = 0; i < load * cores; ++i)); do
  ( while :; do :; done ) &
  busy+=("$!")
done
lost=0
for ((run = 1; run <= runs; ++run)); do
  read -r score top seconds < <(grade_once "loaded-$run" solution)
  printf '  %-14s %7s / %-7s %6s s\n' "loaded $run" "$score" "$top" "$seconds"
  if [[ "$score" != "$top" ]]; then
    lost=1
    grep -E "^ *(FAIL|TIME|CRASH|ERR|✗)|timed out|could not" "$out/log-loaded-$run" | head -20 || true
  fi
done

# An endless loop on the software path (tests/hostile/hostile.json's raster_endless_loop,
# when this build has it): its CPU limit at half scale is 5 s, its wall backstop
# 4 × 5 + 5 = 25 s; under load it must still end inside that.
overran=0
if "$grade" --impl hostile_raster_endless_loop --list >/dev/null 2>&1; then
  read -r score top seconds < <(grade_once loop hostile_raster_endless_loop A3.materials.software 0.5)
  verdict="$(grep -o 'timed out: [^(]*' "$out/log-loop" | head -1 || true)"
  printf '  %-14s %6s s  (%s; bound 25 s + the rerun budget)\n' "endless loop" "$seconds" "${verdict:-?}"
  python3 -c "import sys; sys.exit(0 if float('$seconds') < 25 + 60 else 1)" || overran=1
fi
stop_load
printf 'grade_under_load: idle %s s; %s\n' "$idle_seconds" \
  "$([[ $lost -eq 0 ]] && echo "full marks in $runs of $runs loaded runs" || echo "POINTS LOST under load")"
[[ $lost -eq 0 && $overran -eq 0 ]]
