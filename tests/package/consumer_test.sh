#!/usr/bin/env bash
# Installs the built holdfast into a temporary prefix, then configures, builds and runs the
# consumer project in tests/package/consumer against it.
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
test -f "$work/prefix/lib/cmake/holdfast/holdfastConfig.cmake"
cmake -S "$source/tests/package/consumer" -B "$work/consumer" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >"$work/configure.log"
cmake --build "$work/consumer" -j2 >"$work/build.log"
"$work/consumer/consumer"
