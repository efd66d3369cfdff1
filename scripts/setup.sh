#!/usr/bin/env bash
# Installs what the project needs from Debian 12's packages, and only what is missing.
# As root it runs apt-get; otherwise it prints the exact apt-get line and exits non-zero.
#
#   scripts/setup.sh            build and test dependencies
#   scripts/setup.sh --extra    also what some tests use (scripts/test.sh asks for it):
#                               chromium (the HTML report's screenshot), assimp-testmodels
#                               (the OBJ corpus), clang and libclang-rt-14-dev (libFuzzer)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config python3
  libglm-dev libtinyobjloader-dev libstb-dev catch2 nlohmann-json3-dev libcli11-dev
  python3-glad libosmesa6-dev libegl-dev libglfw3-dev libimgui-dev xvfb xauth libeigen3-dev zlib1g-dev
)
if [[ "${1:-}" == "--extra" ]]; then
  packages+=(chromium assimp-testmodels clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#packages[@]} packages are installed"
  exit 0
fi

line="apt-get install -y --no-install-recommends ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "setup: missing packages: ${missing[*]}" >&2
  echo "setup: run as root:  apt-get update && $line" >&2
  exit 1
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# shellcheck disable=SC2086
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
