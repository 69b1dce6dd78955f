#!/usr/bin/env bash
# The whole CTest suite in an AddressSanitizer + UndefinedBehaviorSanitizer build (issue 9).
# A separate build folder (default build-asan), RelWithDebInfo, any sanitizer report fails the
# test that triggered it (-fno-sanitize-recover=all, see cmake/HoldfastTargets.cmake). Files
# including Simbody keep their -UNDEBUG through the holdfast_simbody target as in every build.
# Usage: bash scripts/test-sanitizers.sh   (env: HOLDFAST_ASAN_BUILD_DIR, CXX, HOLDFAST_JOBS)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HOLDFAST_ASAN_BUILD_DIR:-$root/build-asan}
jobs=${HOLDFAST_JOBS:-2}

start=$(date +%s)
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHOLDFAST_SANITIZE=address,undefined -DHOLDFAST_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j"$jobs"
built=$(date +%s)

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/fuzz/lsan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$build"
status=0
ctest --output-on-failure -j"$jobs" --timeout 1800 || status=$?
end=$(date +%s)
echo "test-sanitizers: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s, ctest exit $status"
exit "$status"
