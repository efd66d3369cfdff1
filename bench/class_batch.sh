#!/usr/bin/env bash
# Class-scale grading: a batch of N (default 50) submissions, graded by
# scripts/grade-class.sh, with the build time apart from the grading time.
#
#   bench/class_batch.sh            50 submissions, all cores
#   bench/class_batch.sh 20 -j 2    20 submissions, 2 at a time
#
# The class: copies of solutions/ (full marks), each seeded bug of tests/mutants applied
# to solutions/ (a few points lost each), untouched stubs (0), and submissions that do
# not compile (0, "compile error"), in that rotation. Needs solutions/ (a staff tree).
set -euo pipefail
n="${1:-50}"
shift || true
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="${CG_BENCH_DIR:-$repo/build/class-bench}"
rm -rf "$work/submissions" "$work/out"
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

CG_CLASS_BUILD="$work/build" "$repo/scripts/grade-class.sh" "$work/submissions" "$work/out" "$@"
python3 - "$work/out/scores.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
by = {}
for r in rows:
    by.setdefault(r["status"], []).append(float(r["score"]))
for status, scores in sorted(by.items()):
    print(f"  {status:14s} {len(scores):3d} submissions, scores {min(scores):g} to {max(scores):g}")
PY
