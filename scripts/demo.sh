#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds holdfast, and runs
# it on the paper's stool task (examples/scenes/stool.yaml), printing the result.
# Usage (as root): bash scripts/demo.sh [SCENE.yaml]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HOLDFAST_BUILD_DIR:-$root/build}
scene=${1:-$root/examples/scenes/stool.yaml}

bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
holdfast="$build/apps/holdfast"

echo
echo "== holdfast check-scene $scene"
"$holdfast" check-scene "$scene"
