#!/usr/bin/env bash
# What the cages cost, measured in one run so that the machine's load is the same for
# both sides of each ratio:
#   1. grading the solutions with every worker in its sandbox (Landlock, namespaces,
#      nobody, a process count of its own, CPU-time accounting) against --no-sandbox;
#   2. building a submission (the solution's files) with cg-build-submission in its
#      compile cage, against the same compiler commands run directly.
# Runs alternate (caged, plain, caged, plain, ...) and the medians are compared.
#
#   bench/cage_cost.sh [BUILD] [--runs N] [--only IDS]
#
# BUILD: a build folder with cg-grade, cg-build-submission and the solution's module
# (default build/dev). The aim: each cage costs under 10%.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$(pwd)"
build="build/dev"
runs=5
only=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) build="$1"; shift ;;
  esac
done
for p in cg-grade cg-build-submission; do
  [[ -x "$build/bin/$p" ]] || { echo "cage_cost: $build/bin/$p is missing; build first" >&2; exit 2; }
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
seconds() { python3 -c "import sys, time; print(f'{time.time() - float(sys.argv[1]):.3f}')" "$1"; }
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

# 1. Grading.
caged=() plain=()
for ((i = 0; i < runs; ++i)); do
  for mode in caged plain; do
    start="$(date +%s.%N)"
    "$build/bin/cg-grade" --no-colour --impl solution --report-dir "$work/report-$mode" ${only:+--only "$only"} \
      $([[ $mode == plain ]] && echo --no-sandbox) >"$work/log-$mode" 2>&1
    s="$(seconds "$start")"
    [[ $mode == caged ]] && caged+=("$s") || plain+=("$s")
  done
done
gc="$(median "${caged[@]}")"
gp="$(median "${plain[@]}")"

# 2. Building: the solution's files as a submission.
submission="$work/submission"
while read -r file; do
  [[ -z "$file" || "$file" == \#* ]] && continue
  mkdir -p "$(dirname "$submission/$file")"
  cp "$repo/solutions/$file" "$submission/$file"
done <"$repo/assignments/student-files.txt"
"$build/bin/cg-build-submission" --submission "$submission" --out "$work/module" --quiet
# The same commands without the cage: the toolchain and flags of cg-config.json, written
# once as a shell script so that the timed part is the compiler alone (as in the cage).
python3 - "$build/cg-config.json" "$work/module/src" "$work/plain" >"$work/plain.sh" <<'PY'
import json, shlex, sys
config, src, out = sys.argv[1:4]
cage = json.load(open(config))["cage"]
flags = " ".join(shlex.quote(f) for f in cage["flags"] if f)
print(f"set -e; mkdir -p {out}; cd {shlex.quote(src)}")
objects = []
for rel in ["a1_vectors/vectors.cpp", "a2_brdf/brdf.cpp", "a3_shading/shading.cpp"]:
    obj = f"{out}/{rel.split('/')[-1]}.o"
    print(f"{cage['cxx']} {flags} -Iinclude -c {rel} -o {obj}")
    objects.append(obj)
print(f"{cage['cxx']} -shared -o {out}/lib.so {' '.join(objects)} {' '.join(cage['glue_objects'])}")
PY
plain_build() { bash "$work/plain.sh"; }
bc=() bp=()
for ((i = 0; i < runs; ++i)); do
  start="$(date +%s.%N)"
  "$build/bin/cg-build-submission" --submission "$submission" --out "$work/module" --quiet
  bc+=("$(seconds "$start")")
  start="$(date +%s.%N)"
  plain_build
  bp+=("$(seconds "$start")")
done
bcm="$(median "${bc[@]}")"
bpm="$(median "${bp[@]}")"

printf 'cage_cost: medians of %d alternating runs on %d cores (load %s)\n' "$runs" "$(nproc)" "$(cut -d' ' -f1 /proc/loadavg)"
printf '  %-44s %8s %8s %8s\n' "" "caged" "plain" "ratio"
python3 - "$gc" "$gp" "$bcm" "$bpm" <<'PY'
import sys
gc, gp, bc, bp = map(float, sys.argv[1:5])
print(f"  {'grading the solutions (s)':44s} {gc:8.2f} {gp:8.2f} {gc / gp:8.3f}")
print(f"  {'building a submission (s)':44s} {bc:8.2f} {bp:8.2f} {bc / bp:8.3f}")
PY
