#!/usr/bin/env bash
# The test suite through CTest: install what is missing, build, run. Fails when a test fails.
#
#   scripts/test.sh            the quick suite (CI on every push, .ci/run): the ci preset, a
#                              build without the fuzzers, the benchmarks and debug info, and
#                              every test but those labelled slow, fuzz or load
#   scripts/test.sh --full     before a release and nightly: the dev preset (everything
#                              built) and every test but the load ones: the quick suite, the
#                              slow staff tests that build the tree again, the fuzzers
#
# Other arguments go to ctest (scripts/test.sh -R mesh). The load tests load the machine
# for minutes: `ctest --preset load` after a --full run (.ci/run nightly does both).
set -euo pipefail
cd "$(dirname "$0")/.."
configure=ci
tests=ci
if [[ "${1:-}" == "--full" ]]; then
  configure=dev
  tests=full
  shift
fi
scripts/setup.sh --extra
cmake --preset "$configure"
cmake --build --preset "$configure"
ctest --preset "$tests" -j "$(nproc)" "$@"
