#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds holdfast, and runs
# it on the paper's stool task (examples/scenes/stool.yaml): validates the scene, then plans the
# whole task with `holdfast plan` (Alg. 1: samples the candidate configurations Q_s, builds and
# searches the operation graph, plans every configuration change as arm motions) and writes
# plan.json; then writes the candidate set Q_s (`holdfast sample`) and reproduces the paper's
# Tables I-III for the task (`holdfast bench`: naive vs containment-based graph building, the
# minimal sequence against the baseline).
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
echo "== holdfast plan $scene --resolution fine -o $out/$task-plan.json"
# Exit 1 (no plan: an impossible operation, no feasible sequence or a budget) is an answer, not
# a crash: the demo reports it and goes on; the incomplete plan is in $task-plan.incomplete.json.
plan_status=0
"$holdfast" plan "$scene" --resolution fine --time-budget 120 -o "$out/$task-plan.json" \
  --stats "$out/$task-plan-stats.json" || plan_status=$?
if [ "$plan_status" -ne 0 ]; then
  [ "$plan_status" -eq 1 ] || exit "$plan_status"
  echo "(holdfast plan found no complete plan: exit 1, see above)"
fi

echo
echo "== holdfast sample $scene --resolution fine -o $out/$task-candidates.json"
"$holdfast" sample "$scene" --resolution fine -o "$out/$task-candidates.json"

echo
echo "== holdfast bench --tasks $task --sizes fine (operation graph, search, baseline)"
"$holdfast" bench --scenes "$(dirname "$scene")" --tasks "$task" --sizes fine --repeat 1 --show-plan \
  --json "$out/$task-bench.json" --markdown "$out/$task-bench.md"
echo
echo "Results: $out/$task-plan.json (or $task-plan.incomplete.json), $out/$task-plan-stats.json,"
echo "         $out/$task-candidates.json, $out/$task-bench.json, $out/$task-bench.md"
