#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan) and runs each for SECONDS (default 120).
# Targets: every holdfast_fuzzer(...) in fuzz/CMakeLists.txt (or $FUZZERS).
# Seed corpora: examples/scenes, robots/baxter/baxter.urdf, tests/data (incl. tests/data/fuzz/<x>
# for target fuzz_<x> or <x>_fuzzer).
# Working corpora and crash files go to $build/fuzz-work/<target>/; a crash input found should be
# copied to tests/data/fuzz/<parser>/ as a regression case (tests/model/fuzz_regression_test.cpp).
# Usage: bash scripts/fuzz.sh [SECONDS]   (env: HOLDFAST_FUZZ_BUILD_DIR, HOLDFAST_JOBS, FUZZERS)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-120}
build=${HOLDFAST_FUZZ_BUILD_DIR:-$root/build-fuzz}
jobs=${HOLDFAST_JOBS:-2}
all_fuzzers=$(sed -n 's/^holdfast_fuzzer(\([A-Za-z0-9_]*\).*/\1/p' "$root/fuzz/CMakeLists.txt" | tr '\n' ' ')
fuzzers=${FUZZERS:-$all_fuzzers}

CC=${CC:-clang} CXX=${CXX:-clang++} cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DHOLDFAST_BUILD_FUZZERS=ON -DHOLDFAST_SANITIZE=address,undefined \
  -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link -DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link \
  -DHOLDFAST_BUILD_TESTS=OFF -DHOLDFAST_BUILD_BENCHMARKS=OFF -DHOLDFAST_BUILD_EXAMPLES=OFF
# shellcheck disable=SC2086
cmake --build "$build" -j"$jobs" --target $fuzzers

seed_dirs() {  # target -> seed folders/files
  case "$1" in
    fuzz_scene_yaml) echo "$root/examples/scenes $root/tests/data/scene $root/tests/data/fuzz/scene" ;;
    fuzz_urdf) echo "$root/robots/baxter $root/tests/data/scene/tiny.urdf $root/tests/data/fuzz/urdf" ;;
    fuzz_stability_json) echo "$root/tests/data/stability $root/tests/data/degenerate $root/tests/data/fuzz/stability" ;;
    *) local stem=${1#fuzz_}; stem=${stem%_fuzzer}
       echo "$root/tests/data/$stem $root/tests/data/fuzz/$stem" ;;
  esac
}
ext_of() {
  case "$1" in fuzz_scene_yaml) echo yaml ;; fuzz_urdf) echo urdf ;; *) echo json ;; esac
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/fuzz/lsan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for f in $fuzzers; do
  work="$build/fuzz-work/$f"
  mkdir -p "$work/corpus" "$work/artifacts"
  ext=$(ext_of "$f")
  for s in $(seed_dirs "$f"); do
    if [ -d "$s" ]; then
      find "$s" -maxdepth 1 -type f -name "*.$ext" -exec cp -n {} "$work/corpus/" \;
      if [ "$(basename "$s")" != baxter ] && [[ "$s" == */fuzz/* ]]; then
        find "$s" -maxdepth 1 -type f -exec cp -n {} "$work/corpus/" \;
      fi
    elif [ -f "$s" ]; then
      cp -n "$s" "$work/corpus/"
    fi
  done
  echo "== $f for ${seconds}s (corpus $(ls "$work/corpus" | wc -l) files)"
  rc=0
  "$build/fuzz/$f" "$work/corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
    -max_len=262144 -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
    >"$work/log.txt" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -1)
  crashes=$(ls "$work/artifacts" | wc -l)
  echo "$f: ${seconds} s, ${execs:-?} executions, exit $rc, artifacts $crashes (in $work/artifacts, log $work/log.txt)"
  [ "$rc" -eq 0 ] || status=1
done
exit "$status"
