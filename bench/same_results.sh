#!/usr/bin/env bash
# Whether two builds' graders give the same results: each implementation graded by both
# (alternately), and the two results.json compared by bench/same_results.py (every
# status, score, summary, detail and metric; timings left out).
#
#   bench/same_results.sh BEFORE AFTER [IMPL...] [-- CG-GRADE OPTIONS]
#
# BEFORE, AFTER: build folders with bin/cg-grade (and a cg-config.json naming the
# modules); IMPL: what --impl takes (default: solution, stubs and every 4th seeded bug of
# tests/mutants/mutants.json). AFTER may be the same folder as BEFORE with the options
# after -- differing: e.g. `bench/same_results.sh build/dev build/dev -- --worker-per-test`
# compares a worker per test (BEFORE) with the persistent workers. Exits 1 if any differ.
set -euo pipefail
cd "$(dirname "$0")/.."
[[ $# -ge 2 ]] || { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
before="$1" after="$2"
shift 2
impls=() beforeArgs=()
while [[ $# -gt 0 ]]; do
  if [[ "$1" == "--" ]]; then shift; beforeArgs=("$@"); break; fi
  impls+=("$1"); shift
done
if [[ ${#impls[@]} -eq 0 ]]; then
  mapfile -t impls < <(python3 -c '
import json
m = json.load(open("tests/mutants/mutants.json"))["mutants"]
print("solution"); print("stubs")
for x in m[::4]: print("mutant_" + x["name"])')
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
differ=0
for impl in "${impls[@]}"; do
  for side in before after; do
    folder="$before"; args=("${beforeArgs[@]}")
    [[ "$side" == after ]] && { folder="$after"; args=(); }
    "$folder/bin/cg-grade" --no-colour --impl "$impl" --report-dir "$work/$side-$impl" "${args[@]}" >"$work/$side-$impl.log" 2>&1 || true
  done
  if out="$(python3 bench/same_results.py "$work/before-$impl/results.json" "$work/after-$impl/results.json" 2>&1)"; then
    echo "$impl: $(tail -1 <<<"$out")"
  else
    differ=$((differ + 1))
    echo "$impl: DIFFERENT"
    sed 's/^/    /' <<<"$out"
  fi
done
echo "${#impls[@]} implementations: $([[ $differ -eq 0 ]] && echo "the same results" || echo "$differ differ")"
[[ $differ -eq 0 ]]
