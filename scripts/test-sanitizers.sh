#!/usr/bin/env bash
# The whole CTest suite in an AddressSanitizer + UndefinedBehaviorSanitizer build (issue 9).
# scripts/test.sh (and so .ci/run) runs it after the Release suite.
#
# A separate build folder (default build-asan). Any sanitizer report fails the test that
# triggered it (-fno-sanitize-recover=all, see cmake/HoldfastTargets.cmake; leaks too, with the
# third-party suppressions of fuzz/lsan.supp, each with its reason). Files including Simbody keep
# their -UNDEBUG through the holdfast_simbody target as in every build.
#
# The cut that keeps this build affordable:
#  * RelWithDebInfo (-O2 -g: line numbers in the reports, tests not slowed further by -O0);
#  * no benchmarks, no fuzzers (they have their own ASan build: scripts/fuzz.sh);
#  * Simulation.CvodeAgreesWithSimbodyCPodes excluded: Simbody's own CPodes integrator (the
#    cross-check, not holdfast's) aborts on an assertion inside Debian's libSimTKmath
#    (nvector_SimTK.h: !treatAsConst) in this build only; the Release suite runs it.
#  * PlanTask.StoolPlansAtTheFineSize... excluded: a whole fine-size plan of the stool (about
#    45 s in Release, some 25 min under the sanitizers); the Release suite runs it, and the
#    rectangle_cut plan covers the same code under the sanitizers. The same for
#    PlanTask.TheWaveCutTask... (fine size, 13 s in Release; over its 600 s test timeout under
#    the sanitizers) and dds.serve_real_... / dds.fastdds_interop_real_serve (the real planner
#    on tests/data/dds/stool_on_stand.yaml: 94 s in Release since one press no longer slides a
#    board it would turn; the client gives up after 300 s under the sanitizers); their fake
#    modes run here.
#  * one test excluded: package.consumer_builds_against_installed_holdfast installs the
#    (ASan-instrumented) static libraries and builds a consumer without the sanitizer runtime,
#    which cannot link; it tests the installed package, not code, and runs in the Release suite.
# Usage: bash scripts/test-sanitizers.sh   (env: HOLDFAST_ASAN_BUILD_DIR, CXX, HOLDFAST_JOBS)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HOLDFAST_ASAN_BUILD_DIR:-$root/build-asan}
jobs=${HOLDFAST_JOBS:-2}

start=$(date +%s)
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHOLDFAST_SANITIZE=address,undefined -DHOLDFAST_BUILD_BENCHMARKS=OFF \
  -DHOLDFAST_BUILD_FUZZERS=OFF >"$build/configure.log" 2>&1 || {
  cat "$build/configure.log" >&2; echo "test-sanitizers: cmake configure failed" >&2; exit 1; }
echo "test-sanitizers: compiling into $build with $jobs jobs"
cmake --build "$build" -j"$jobs"
built=$(date +%s)

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/fuzz/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
cd "$build"
status=0
ctest --output-on-failure -j"$jobs" --timeout 1800 \
  -E '^(package\.consumer_builds_against_installed_holdfast|Simulation\.CvodeAgreesWithSimbodyCPodes|PlanTask\.StoolPlansAtTheFineSizeAndEveryTrajectoryPassesTheIndependentCheck|PlanTask\.TheWaveCutTaskPlansAndPassesTheIndependentCheck|dds\.serve_real_bad_requests_late_joiner_restart|dds\.fastdds_interop_real_serve)$' \
  || status=$?
end=$(date +%s)
echo "test-sanitizers: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s, ctest exit $status"
exit "$status"
