#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds holdfast, and runs
# it on the paper's stool task (examples/scenes/stool.yaml): validates the scene, samples the
# candidate configurations Q_s, builds and searches the operation graph (naive and
# containment-based, Alg. 1-3), and prints the minimal sequence's figures against the baseline.
# Outputs go to out/. Usage (as root): bash scripts/demo.sh [SCENE.yaml]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HOLDFAST_BUILD_DIR:-$root/build}
scene=$(realpath "${1:-$root/examples/scenes/stool.yaml}")
out=$root/out
task=$(basename "$scene" .yaml)

bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
holdfast="$build/apps/holdfast"
mkdir -p "$out"

echo
echo "== holdfast check-scene $scene"
"$holdfast" check-scene "$scene"

echo
echo "== holdfast sample $scene --resolution fine -o $out/$task-candidates.json"
"$holdfast" sample "$scene" --resolution fine -o "$out/$task-candidates.json"

echo
echo "== holdfast bench --tasks $task --sizes fine (operation graph, search, baseline)"
"$holdfast" bench --scenes "$(dirname "$scene")" --tasks "$task" --sizes fine --repeat 1 --show-plan \
  --json "$out/$task-bench.json" --markdown "$out/$task-bench.md"
echo
echo "Results: $out/$task-candidates.json, $out/$task-bench.json, $out/$task-bench.md"
