#!/usr/bin/env bash
# The build of one submission in a class batch (cg-build-submission, in its compile
# cage), measured apart from its grading: wall and CPU seconds per submission, and where
# they go: grade-class.sh's staging before it (stage_submission.py), the build's own
# staging, the cage's set-up, each compiler run (which file, which flags, with the
# precompiled headers or not) and the link.
#
#   bench/submission_build.sh [BUILD] [--runs N]
#   bench/submission_build.sh BUILD --before OLD     OLD's cg-build-submission, then BUILD's
#   bench/submission_build.sh BUILD --same [--grade N] [--bugs N]
#
# --same checks instead that the precompiled headers and the stubs' objects change
# nothing: the solution, the stubs and every seeded bug of tests/mutants (--bugs: the
# first N) are built with them and with --no-pch, and their objects compared (without
# their debug information, which names the folders the headers were read from); the
# solution, the stubs and the first N (--grade, default 3) seeded bugs are also graded
# both ways with BUILD's cg-grade and their results.json compared (all but the times,
# with each side's module folder, which a GLSL CG_TODO's place names, as OUT/).
#
# BUILD (default build/dev) and OLD are build folders with bin/cg-build-submission and
# its cg-config.json (OLD may be a copy of an older program: OLD/bin/cg-build-submission
# beside OLD/cg-config.json). The submissions are those of bench/class_batch.sh's class:
# a copy of solutions/, a seeded bug, the untouched stubs, one that does not compile;
# the mean over the class is weighted as class_batch.sh mixes them (3, 5, 1, 1 in 10).
# Runs alternate (OLD, BUILD, OLD, BUILD, ...) so that both sides see the same load;
# medians are printed, with the load average. Needs solutions/ (a staff tree).
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$(pwd)"
build="build/dev"
before=""
runs=5
same=""
grade=3
bugs=100000
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs) runs="${2:?--runs needs a number}"; shift 2 ;;
    --same) same=1; shift ;;
    --grade) grade="${2:?--grade needs a number}"; shift 2 ;;
    --bugs) bugs="${2:?--bugs needs a number}"; shift 2 ;;
    --before) before="$(cd "${2:?--before needs a build folder}" && pwd)"; shift 2 ;;
    -h|--help) sed -n '2,26p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) build="$1"; shift ;;
  esac
done
build="$(cd "$build" && pwd)"
for b in "$build" ${before:+"$before"}; do
  [[ -x "$b/bin/cg-build-submission" ]] || { echo "submission_build: $b/bin/cg-build-submission is missing; build it first" >&2; exit 2; }
done
[[ -d "$repo/solutions" ]] || { echo "submission_build: needs solutions/ (a staff tree)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

if [[ -n "$same" ]]; then
python3 - "$repo" "$work" "$build" "$grade" "$bugs" <<'PY'
import concurrent.futures, json, os, shutil, subprocess, sys

repo, work, build, grade, bugs = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
files = [l.strip() for l in open(os.path.join(repo, "assignments/student-files.txt"))
         if l.strip() and not l.startswith("#")]
mutants = json.load(open(os.path.join(repo, "tests/mutants/mutants.json")))["mutants"][:bugs]
subs = {}
def make(name, mutant=None, stubs=False):
    folder = os.path.join(work, "submissions", name)
    os.makedirs(folder)
    if not stubs:
        for f in files:
            os.makedirs(os.path.dirname(os.path.join(folder, f)), exist_ok=True)
            shutil.copyfile(os.path.join(repo, "solutions", f), os.path.join(folder, f))
    for e in (mutant.get("edits", [mutant]) if mutant else []):
        path = os.path.join(folder, e["file"])
        text = open(path).read()
        open(path, "w").write(text.replace(e["find"], e["replace"]))
    subs[name] = folder
make("solution")
make("stubs", stubs=True)
for m in mutants:
    make("bug_" + m["name"], m)

def build_both(name):
    outs = {}
    for side, extra in (("pch", []), ("plain", ["--no-pch"])):
        out = os.path.join(work, "out", side, name)
        p = subprocess.run([build + "/bin/cg-build-submission", "--submission", subs[name], "--out", out, "--quiet",
                            "--timings"] + extra, capture_output=True, text=True)
        outs[side] = (p.returncode, out)
    (rc_a, a), (rc_b, b) = outs["pch"], outs["plain"]
    if rc_a != rc_b:
        return name, f"exit {rc_a} with the precompiled headers, {rc_b} without", 0
    if rc_a != 0:
        same = open(os.path.join(a, "compile-errors.txt")).read() == open(os.path.join(b, "compile-errors.txt")).read()
        return name, None if same else "the compile errors differ", 0
    timing = json.load(open(os.path.join(a, "timings.json")))
    used = timing["files_with_pch"] + timing.get("files_from_stubs", 0)
    # Each student file's object: compiled into obj/, or the stub's object of the build.
    for run in timing["runs"]:
        if run["what"] == "link":
            continue
        stub = run["what"].endswith(": the stub's object")
        rel = run["what"].split(":")[0] if stub else run["what"].split()[1]
        o = os.path.splitext(os.path.basename(rel))[0] + ".o"
        stripped = []
        for side, made in ((a, run["command"][0] if stub else os.path.join(a, "obj", o)), (b, os.path.join(b, "obj", o))):
            target = os.path.join(side, "stripped-" + o)
            subprocess.run(["objcopy", "--strip-debug", made, target], check=True)
            stripped.append(open(target, "rb").read())
        if stripped[0] != stripped[1]:
            return name, f"{o} differs", used
    return name, None, used

with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
    checked = list(pool.map(build_both, subs))
bad = [(n, why) for n, why, _ in checked if why]
with_pch = sum(u for _, _, u in checked)
print(f"submission_build --same: {len(checked)} submissions (the solution, the stubs, {len(mutants)} seeded bugs) "
      f"built with and without the precompiled headers ({with_pch} files compiled with them or "
      f"linked from the stubs' objects): "
      f"{len(checked) - len(bad)} the same objects")
for n, why in bad:
    print(f"  DIFFERENT: {n}: {why}")

def results(path):
    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if k not in ("execution_time", "seconds")}
        if isinstance(x, list):
            return [strip(v) for v in x]
        return x
    # The staged shaders' folder (named in a GLSL CG_TODO's place) is each side's own.
    text = open(path).read()
    for side in ("pch", "plain"):
        text = text.replace(os.path.join(work, "out", side) + "/", "OUT/")
    return strip(json.loads(text))

graded = ["solution", "stubs"] + ["bug_" + m["name"] for m in mutants[:grade]]
differ = 0
for name in graded:
    got = []
    for side in ("pch", "plain"):
        report = os.path.join(work, "report", side, name)
        p = subprocess.run([build + "/bin/cg-grade", "--no-colour", "--impl", os.path.join(work, "out", side, name) + "/",
                            "--report-dir", report], capture_output=True, text=True)
        got.append(results(os.path.join(report, "results.json")) if os.path.exists(os.path.join(report, "results.json"))
                   else f"no results.json (exit {p.returncode})")
    same = got[0] == got[1]
    differ += not same
    score = got[0]["score"] if isinstance(got[0], dict) else got[0]
    print(f"  graded both ways: {name}: results.json {'the same' if same else 'DIFFERENT'} (score {score})")
sys.exit(1 if bad or differ else 0)
PY
exit $?
fi

python3 - "$repo" "$work" "$runs" "$build" ${before:+"$before"} <<'PY'
import json, os, resource, shutil, statistics, subprocess, sys, time

repo, work, runs, after = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
before = sys.argv[5] if len(sys.argv) > 5 else None
files = [l.strip() for l in open(os.path.join(repo, "assignments/student-files.txt"))
         if l.strip() and not l.startswith("#")]
mutant = json.load(open(os.path.join(repo, "tests/mutants/mutants.json")))["mutants"][0]

def solution_copy(folder):
    for f in files:
        os.makedirs(os.path.dirname(os.path.join(folder, f)), exist_ok=True)
        shutil.copyfile(os.path.join(repo, "solutions", f), os.path.join(folder, f))

# The class of bench/class_batch.sh, one of each kind, and its mix of them.
kinds = {"solution": 3, "seeded bug": 5, "stubs": 1, "compile error": 1}
subs = {}
for kind in kinds:
    folder = os.path.join(work, "submissions", kind.replace(" ", "_"))
    os.makedirs(folder)
    if kind != "stubs":
        solution_copy(folder)
    if kind == "seeded bug":
        for e in mutant.get("edits", [mutant]):
            path = os.path.join(folder, e["file"])
            text = open(path).read()
            open(path, "w").write(text.replace(e["find"], e["replace"]))
    if kind == "compile error":
        open(os.path.join(folder, "a2_brdf/brdf.cpp"), "a").write("\nthis line does not compile\n")
    subs[kind] = folder

def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime

def timed(argv):
    cpu, start = children_cpu(), time.monotonic()
    p = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return p.returncode, time.monotonic() - start, children_cpu() - cpu

sides = ([("before", before)] if before else []) + [("after", after)]
has_timings = {}
for side, b in sides:
    text = subprocess.run([b + "/bin/cg-build-submission", "--help"], capture_output=True, text=True).stdout
    has_timings[side] = "--timings" in text

load_start = open("/proc/loadavg").read().split()[:3]
results = {side: {kind: [] for kind in kinds} for side, _ in sides}   # (wall, cpu)
splits = {side: {kind: [] for kind in kinds} for side, _ in sides}    # timings.json
staging = []                                                          # stage_submission.py
expect = {"solution": 0, "seeded bug": 0, "stubs": 0, "compile error": 1}
for i in range(runs):
    # grade-class.sh stages each submission with stage_submission.py before the build.
    rc, wall, cpu = timed(["python3", os.path.join(repo, "scripts/gradescope/stage_submission.py"),
                           subs["solution"], repo, os.path.join(work, "stage"), os.path.join(work, "files.json")])
    staging.append((wall, cpu))
    for side, b in sides:
        for kind, folder in subs.items():
            out = os.path.join(work, "out", side, kind.replace(" ", "_"))
            argv = [b + "/bin/cg-build-submission", "--submission", folder, "--out", out, "--quiet"]
            if has_timings[side]:
                argv.append("--timings")
            rc, wall, cpu = timed(argv)
            if rc != expect[kind]:
                sys.exit(f"submission_build: {side}: the {kind} submission exited {rc}, not {expect[kind]}")
            results[side][kind].append((wall, cpu))
            if has_timings[side]:
                splits[side][kind].append(json.load(open(os.path.join(out, "timings.json"))))
load_end = open("/proc/loadavg").read().split()[:3]

med = statistics.median
cores = os.cpu_count()
print(f"submission_build: {runs} runs of each, alternating; {cores} cores; load average "
      f"{' '.join(load_start)} at the start, {' '.join(load_end)} at the end")
print(f"  grade-class.sh's staging (stage_submission.py, the solution): {med(w for w, _ in staging):.2f} s wall, "
      f"{med(c for _, c in staging):.2f} s CPU")
mean_cpu = {}
for side, b in sides:
    print(f"  {side}: {b}/bin/cg-build-submission")
    total_w = total_c = 0.0
    for kind, weight in kinds.items():
        w, c = med(x for x, _ in results[side][kind]), med(y for _, y in results[side][kind])
        total_w += weight * w
        total_c += weight * c
        print(f"    {kind:14s} {w:5.2f} s wall, {c:5.2f} s CPU")
    n = sum(kinds.values())
    mean_cpu[side] = total_c / n
    print(f"    class mean     {total_w / n:5.2f} s wall, {total_c / n:5.2f} s CPU per submission "
          f"(class_batch.sh's mix: {', '.join(f'{v} {k}' for k, v in kinds.items())} in {n})")
    if not has_timings[side]:
        print("    (this program has no --timings: no split)")
        continue
    # The split of the solution's build, and what each run compiled and how.
    t = splits[side]["solution"]
    print(f"    the solution's build, split (median): staging {med(x['staging_s'] for x in t) * 1000:.0f} ms, "
          f"cage set-up {med(x['cage_setup_s'] for x in t) * 1000:.0f} ms, "
          f"{t[0].get('files_with_pch', 0)} of {t[0].get('files', 0)} files with precompiled headers")
    st = splits[side]["stubs"][0]
    if "files_from_stubs" in st:
        print(f"    the stubs' build: {st['files_from_stubs']} of {st['files']} files linked from the stubs' objects of "
              f"this build, {st['files_with_pch']} compiled with precompiled headers")
    flags = None
    for j, run in enumerate(t[0]["runs"]):
        command = run["command"]
        what = run["what"]
        walls = [x["runs"][j]["wall_s"] for x in t if len(x["runs"]) > j]
        cpus = [x["runs"][j]["cpu_s"] for x in t if len(x["runs"]) > j]
        cages = [x["runs"][j]["cage_s"] for x in t if len(x["runs"]) > j]
        print(f"      {what:55s} {med(walls):5.2f} s wall, {med(cpus):5.2f} s CPU "
              f"(cage entry {med(cages) * 1000:.0f} ms)")
        if what.startswith("compile") and flags is None:
            flags = " ".join(a for a in command[1:] if a.startswith("-") and a not in ("-c", "-o", "-include"))
    if flags:
        print(f"      compiler flags: {flags}")
    for kind in ("stubs", "compile error"):
        x = splits[side][kind][0]
        runs_text = ", ".join(r["what"].replace("compile ", "") for r in x["runs"])
        print(f"    {kind}: {len(x['runs'])} steps ({runs_text})")
if before:
    print(f"  after / before, CPU per submission in the class mix: {mean_cpu['after'] / mean_cpu['before']:.2f}")
PY
