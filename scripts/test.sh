#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: installs what is missing, builds (Release)
# and runs every test with CTest, then runs the suite again in an AddressSanitizer +
# UndefinedBehaviorSanitizer build (scripts/test-sanitizers.sh, folder build-asan/ or
# $HOLDFAST_ASAN_BUILD_DIR). .ci/run calls exactly this.
# Usage (as root): bash scripts/test.sh   (HOLDFAST_SANITIZERS=0: the Release suite only)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HOLDFAST_BUILD_DIR:-$root/build}

bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
(cd "$build" && ctest --output-on-failure -j"${HOLDFAST_JOBS:-2}" --timeout 900)
if [ "${HOLDFAST_SANITIZERS:-1}" != 0 ]; then
  bash "$root/scripts/test-sanitizers.sh"
fi
