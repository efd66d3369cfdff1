#!/usr/bin/env bash
# The whole test suite: install what is missing, build everything (stubs, solutions,
# the test submissions), run every Catch2 test case through CTest. Fails when one fails.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --extra
cmake --preset dev
cmake --build --preset dev
ctest --preset dev -j "$(nproc)" "$@"
