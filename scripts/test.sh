#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: installs what is missing, builds (Release)
# and runs every test with CTest. .ci/run calls exactly this.
# Usage (as root): bash scripts/test.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HOLDFAST_BUILD_DIR:-$root/build}

bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
cd "$build"
ctest --output-on-failure -j"${HOLDFAST_JOBS:-2}" --timeout 900
