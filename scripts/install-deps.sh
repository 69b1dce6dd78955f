#!/usr/bin/env bash
# Installs every Debian 12 package holdfast needs to build, test and run. Idempotent and
# non-interactive: packages already present are skipped, so a second run takes a second.
# Usage (as root): bash scripts/install-deps.sh
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config git clang libclang-rt-14-dev
  # the seven libraries of the design
  libsimbody-dev libsundials-dev libeigen3-dev libompl-dev libfcl-dev liburdfdom-dev
  cyclonedds-dev cyclonedds-tools
  # OMPL's CMake config names these boost libraries
  libboost-filesystem-dev libboost-system-dev libboost-serialization-dev
  # helpers
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  # an independent LP solver, used only by the tests to cross-check the stability solver
  coinor-libclp-dev
  # network namespaces for the DDS tests
  iproute2 util-linux
  # an independent DDS vendor for the interop test (fastddsgen needs Java)
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # the 3-D viewer's browser test (headless Chromium driven by playwright-core from npm)
  chromium
)
# The viewer's JavaScript is bundled at build time with node and npm (viewer/, view/CMakeLists.txt).
# Debian's nodejs and npm only where no node is installed (a NodeSource node brings its own npm,
# which Debian's npm package would conflict with).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run as root (or: sudo bash $0)" >&2
  exit 1
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
