#!/usr/bin/env bash
# cg-view's frame time (issue 14, item 8): the bunny, Phong shading, 1280×720, under Xvfb
# and llvmpipe, the camera orbiting 1° every frame (so every frame is a new picture), the
# panel shown. Idle, then with a real build beside it: LOADJOBS loops (default: one per
# core, as make -jN) each compiling the framework's scene.cpp, the JSON-heavy source,
# again and again with the build's own command from compile_commands.json. Prints the
# mean and 95th-percentile frame time and fps against the targets (≥ 30 fps at p95 idle,
# ≥ 20 fps loaded), then where a frame spends its time, stage by stage (cg-view
# --print-frame-time: GL stages end with a glFinish, see frame_times.h).
#
#   bench/view_frame_time.sh [BUILD] [--frames N] [--before CG_VIEW] [--load-jobs J] [--quick]
#
# BUILD: a build folder with cg-view and the solution's module (default build/dev).
# --before CG_VIEW: a second cg-view binary (e.g. a copy of an older build's, kept in its
# bin/ so that it finds its cg-config.json), run alternately with BUILD's under the same
# conditions: before and after in one run. --quick: 10 frames, one idle run, no load
# (CTest's smoke test: the script, cg-view's options and its output still fit together). Extra arguments after -- go to every cg-view (e.g. -- --no-ui).
# Measures; asserts nothing about the figures (a shared machine's are for people to
# read). Exits 1 only if a cg-view printed no frame time.
set -euo pipefail
cd "$(dirname "$0")/.."
build="build/dev"
frames=200
before=""
loadjobs="$(nproc)"
quick=0
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --frames) frames="$2"; shift 2 ;;
    --before) before="$2"; shift 2 ;;
    --load-jobs) loadjobs="$2"; shift 2 ;;
    --quick) quick=1; frames=10; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,/^set -e/p' "$0" | grep '^#' | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) build="$1"; shift ;;
  esac
done
after="$build/bin/cg-view"
[[ -x "$after" ]] || { echo "view_frame_time: $after is missing; build cg-view first" >&2; exit 2; }
[[ -z "$before" || -x "$before" ]] || { echo "view_frame_time: --before $before is not a program" >&2; exit 2; }
command -v xvfb-run >/dev/null || { echo "view_frame_time: skipped, xvfb-run is not installed (Debian: xvfb)"; exit 0; }

out="$(mktemp -d)"
loops=()
stop_load() {
  # Each loop is a subshell of its own process group (set -m): the group is ended, the
  # compiler it is running with it.
  for pid in "${loops[@]}"; do kill -- "-$pid" 2>/dev/null || true; done
  for pid in "${loops[@]}"; do wait "$pid" 2>/dev/null || true; done
  loops=()
}
trap 'stop_load; rm -rf "$out"' EXIT

# The load: the build's own compile command of framework/src/scene.cpp, its object sent
# to the temporary folder.
compile_command() {
  python3 - "$build/compile_commands.json" "$1" <<'PY'
import json, shlex, sys
for entry in json.load(open(sys.argv[1])):
    if entry["file"].endswith("framework/src/scene.cpp"):
        args = shlex.split(entry["command"]) if "command" in entry else entry["arguments"]
        if "-o" in args:
            args[args.index("-o") + 1] = sys.argv[2]
        print("cd " + shlex.quote(entry["directory"]) + " && " + " ".join(shlex.quote(a) for a in args))
        break
PY
}
start_load() {
  local i command
  for ((i = 0; i < loadjobs; ++i)); do
    command="$(compile_command "$out/load-$i.o")"
    [[ -n "$command" ]] || { echo "view_frame_time: no compile command for scene.cpp in $build" >&2; exit 2; }
    set -m
    ( while :; do bash -c "$command" >/dev/null 2>&1 || true; done ) &
    set +m
    loops+=("$!")
  done
  sleep 3  # the compilers past their start-up, into parsing and optimizing
}

# One run: "mean p95 stages..." from cg-view's --print-frame-time lines.
measure() {
  local name="$1" program="$2" log="$out/$1.log"
  xvfb-run -a -s "-screen 0 1280x800x24" "$program" meshes/scenes/a3_bunny.json --impl solution --shading phong \
    --size 1280x720 --orbit-demo 1 --frames "$frames" --print-frame-time ${extra[@]+"${extra[@]}"} >"$log" 2>&1 || true
  python3 - "$log" "$name" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"frame time: mean ([\d.]+) ms, p95 ([\d.]+) ms", text)
s = re.search(r"frame stages \(ms, mean/p95\): ([^;]*)(?:; cpu \(ms, mean\): ([^;]*))?", text)
if not m:
    sys.stderr.write(f"view_frame_time: {sys.argv[2]}: no frame time in cg-view's output:\n{text[-2000:]}\n")
    print("- - -")
else:
    if s:
        cpu = dict(re.findall(r"(\w+) ([\d.]+)", s.group(2) or ""))
        stages = ";".join(f"{k}={v} ({cpu.get(k, '-')})" for k, v in re.findall(r"(\w+) ([\d.]+(?:/[\d.]+)?)", s.group(1)))
    else:
        stages = "-"
    print(m.group(1), m.group(2), stages)
PY
}

programs=()
names=()
if [[ -n "$before" ]]; then programs+=("$before"); names+=("before"); fi
programs+=("$after"); names+=("$([[ -n "$before" ]] && echo after || echo cg-view)")

declare -A mean p95 stages loadavg
failed=0
runs_of() { [[ $quick == 1 ]] && echo 1 || echo 2; }
loads=(idle loaded)
[[ $quick == 1 ]] && loads=(idle)
for load in "${loads[@]}"; do
  [[ "$load" == loaded ]] && start_load
  # Alternating, twice each (once in --quick): a drift of the machine's load shows in
  # both binaries' figures alike, and every run is printed.
  for ((run = 1; run <= $(runs_of "$load"); ++run)); do
    for i in "${!programs[@]}"; do
      key="${names[$i]}-$load-$run"
      # The machine's one-minute load average as the run starts: "idle" is only as idle
      # as the machine was.
      loadavg[$key]="$(cut -d' ' -f1 /proc/loadavg)"
      read -r m p s < <(measure "$key" "${programs[$i]}")
      mean[$key]="$m"; p95[$key]="$p"; stages[$key]="$s"
      [[ "$m" != "-" ]] || failed=1
    done
  done
  [[ "$load" == loaded ]] && stop_load
done

echo "view_frame_time: bunny (meshes/scenes/a3_bunny.json), Phong shading, 1280x720, panel shown, orbiting 1°/frame,"
echo "  $frames frames per run, under Xvfb on $(nproc) cores$([[ $quick == 1 ]] && echo "; --quick: no loaded run" || echo "; loaded: $loadjobs loops compiling framework/src/scene.cpp")"
echo
echo "| cg-view | load | run | load average | mean ms | p95 ms | fps (mean) | fps (p95) | target (p95) | met |"
echo "|---|---|---|---:|---:|---:|---:|---:|---:|---|"
for load in "${loads[@]}"; do
  target=$([[ "$load" == idle ]] && echo 30 || echo 20)
  for ((run = 1; run <= $(runs_of "$load"); ++run)); do
    for name in "${names[@]}"; do
      key="$name-$load-$run"
      python3 - "$name" "$load" "$run" "${loadavg[$key]}" "${mean[$key]}" "${p95[$key]}" "$target" <<'PY'
import sys
name, load, run, average, mean, p95, target = sys.argv[1:]
if mean == "-":
    print(f"| {name} | {load} | {run} | {average} | - | - | - | - | {target} fps | no output |")
else:
    m, p = float(mean), float(p95)
    print(f"| {name} | {load} | {run} | {average} | {m:.1f} | {p:.1f} | {1000/m:.0f} | {1000/p:.0f} | {target} fps | "
          f"{'yes' if 1000 / p >= float(target) else 'no'} |")
PY
    done
  done
done
echo
echo "Where the frame goes, first run of each: wall ms, mean/p95, and in parentheses the CPU ms of the"
echo "whole process (llvmpipe's threads too) per frame, which the load stretches less; GL stages end with glFinish"
header="| cg-view | load |"
rule="|---|---|"
for stage in input prepare scene present panel ui readback swap other; do header+=" $stage |"; rule+="---:|"; done
echo "$header"
echo "$rule"
for load in "${loads[@]}"; do
  for name in "${names[@]}"; do
    s="${stages[$name-$load-1]}"
    row="| $name | $load |"
    for stage in input prepare scene present panel ui readback swap other; do
      value="$(tr ';' '\n' <<<"$s" | sed -n "s/^$stage=//p")"
      row+=" ${value:--} |"
    done
    echo "$row"
  done
done
exit "$failed"
