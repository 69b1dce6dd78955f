#!/usr/bin/env bash
# Configures and builds holdfast (Release) into build/ (or $HOLDFAST_BUILD_DIR).
# Usage: bash scripts/build.sh [extra cmake -D options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HOLDFAST_BUILD_DIR:-$root/build}
jobs=${HOLDFAST_JOBS:-2}

mkdir -p "$build"
log="$build/configure.log"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >"$log" 2>&1 || {
  cat "$log" >&2; echo "build: cmake configure failed (log: $log)" >&2; exit 1; }
echo "build: compiling into $build with $jobs jobs"
cmake --build "$build" -j"$jobs"
