#!/usr/bin/env bash
# Gradescope: runs once, as root, when Gradescope builds the autograder's image (choose
# a Debian 12 or Ubuntu 24.04 base image: the packages are Debian 12's). It installs the
# packages the grader needs (the course's own scripts/setup.sh: only what is missing),
# then configures and builds the grader once, with the stubs, so that run_autograder
# only compiles the submission's own files.
#
# Layout (the bundle's zip is unpacked in /autograder/source):
#   source/setup.sh, source/run_autograder   these scripts
#   source/course/                           the grader's tree: the student release plus
#                                            the hidden tests (never solutions/)
#   source/build/                            the build this script makes
# The environment variables of run_autograder (AUTOGRADER_ROOT, CG_GRADER_*) apply here too.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
export AUTOGRADER_ROOT="${AUTOGRADER_ROOT:-/autograder}"
export CG_GRADER_SOURCE="${CG_GRADER_SOURCE:-$here/course}"
export CG_GRADER_BUILD="${CG_GRADER_BUILD:-$here/build}"

# 1. Packages (apt-get as root; nothing to do when all are there).
"$CG_GRADER_SOURCE/scripts/setup.sh"

# 2. The grader, built once with the stubs (no submission yet).
CG_GRADER_SUBMISSION="$CG_GRADER_SOURCE/assignments" "$here/run_autograder" --build-only

# 3. Permissions. cg-grade runs as root and drops each test's worker to nobody, which
# must read the build, the scenes and the shaders; grader/ (the rubric and the hidden
# tests' references) stays readable by root alone.
chmod a+rx "$here" "$AUTOGRADER_ROOT" 2>/dev/null || true
chmod -R a+rX "$CG_GRADER_SOURCE" "$CG_GRADER_BUILD"
chmod -R go-rwx "$CG_GRADER_SOURCE/grader"
echo "setup: the grader is built in $CG_GRADER_BUILD"
