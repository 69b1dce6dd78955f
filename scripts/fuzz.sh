#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan) and runs each for SECONDS (default 120).
# Seed corpora: examples/scenes, robots/baxter/baxter.urdf, tests/data (incl. tests/data/fuzz).
# Working corpora and crash files go to $build/fuzz-work/<target>/; a crash input found should be
# copied to tests/data/fuzz/<parser>/ as a regression case (tests/model/fuzz_regression_test.cpp).
# Usage: bash scripts/fuzz.sh [SECONDS]   (env: HOLDFAST_FUZZ_BUILD_DIR, HOLDFAST_JOBS, FUZZERS)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-120}
build=${HOLDFAST_FUZZ_BUILD_DIR:-$root/build-fuzz}
jobs=${HOLDFAST_JOBS:-2}
fuzzers=${FUZZERS:-fuzz_scene_yaml fuzz_urdf fuzz_stability_json}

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
    fuzz_stability_json) echo "$root/tests/data/stability $root/tests/data/fuzz/stability" ;;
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
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$work/log.txt" | tail -2 || true
  crashes=$(ls "$work/artifacts" | wc -l)
  echo "$f: exit $rc, artifacts $crashes (in $work/artifacts, log $work/log.txt)"
  [ "$rc" -eq 0 ] || status=1
done
exit "$status"
