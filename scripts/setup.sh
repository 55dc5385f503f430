#!/usr/bin/env bash
# Installs smear's build dependencies from Debian's packages, builds it (Release) into
# build/, and runs `smear predict` on the shipped example.
#   bash scripts/setup.sh            install + build + example
#   bash scripts/setup.sh --no-run   install + build only
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake ninja-build pkg-config git
  libeigen3-dev libgsl-dev libnlopt-dev libnlopt-cxx-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libcairo2-dev libomp-dev
  python3 jq)  # python3, jq: the validation and benchmark scripts (scripts/, bench/)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"

if [ "${1:-}" != "--no-run" ]; then
  ./build/cli/smear predict --strat data/examples/stratigraphy.json --fault data/examples/fault.json
fi
