#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what is missing, builds holdfast, and runs
# it on the paper's rectangular-cut task (examples/scenes/rectangle_cut.yaml): validates the scene, then plans the
# whole task with `holdfast plan` (Alg. 1: samples the candidate configurations Q_s, builds and
# searches the operation graph, plans every configuration change as arm motions) and writes
# plan.json with its pictures and 3-D viewer; verifies the plan in simulation (`holdfast verify`:
# Baxter's grippers, the object and its supports in Simbody, integrated by CVODE, every
# operation's wrench applied, every motion replayed) and draws the simulated drift into the
# pictures (`holdfast render`); then writes the candidate set Q_s (`holdfast sample`) and reproduces the paper's
# Tables I-III for the task (`holdfast bench`: naive vs containment-based graph building, the
# minimal sequence against the baseline).
# Outputs go to out/. Usage (as root): bash scripts/demo.sh [SCENE.yaml]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${HOLDFAST_BUILD_DIR:-$root/build}
scene=$(realpath "${1:-$root/examples/scenes/rectangle_cut.yaml}")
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
# plan_and_verify SCENE NAME: holdfast plan (exit 1 = no plan: an answer, reported, not a crash),
# then, when it planned, holdfast verify and holdfast render with the simulated drift.
plan_and_verify() {
  local scene=$1 name=$2 status=0
  echo "== holdfast plan $scene --resolution fine -o $out/$name-plan.json"
  "$holdfast" plan "$scene" --resolution fine --time-budget 120 -o "$out/$name-plan.json" \
    --stats "$out/$name-plan-stats.json" || status=$?
  if [ "$status" -ne 0 ]; then
    [ "$status" -eq 1 ] || exit "$status"
    echo "(holdfast plan found no complete plan for $name: exit 1, see above)"
    return
  fi
  echo
  echo "== holdfast verify $out/$name-plan.json --json $out/$name-verify.json"
  status=0
  "$holdfast" verify "$out/$name-plan.json" --json "$out/$name-verify.json" || status=$?
  [ "$status" -le 1 ] || exit "$status"
  [ "$status" -eq 0 ] || echo "(holdfast verify: not everything was verified stable, see above)"
  echo
  echo "== holdfast render $out/$name-plan.json -o $out/$name-plan-render --verification $out/$name-verify.json"
  "$holdfast" render "$out/$name-plan.json" -o "$out/$name-plan-render" \
    --verification "$out/$name-verify.json"
  echo
}
plan_and_verify "$scene" "$task"
# The paper's stool task: 28 cuts, holes and an insert, the board moved between a table and an
# L-shaped support (about 20 s to plan; its plan verifies in every operation and motion step).
plan_and_verify "$root/examples/scenes/stool.yaml" stool

echo
echo "== holdfast sample $scene --resolution fine -o $out/$task-candidates.json"
"$holdfast" sample "$scene" --resolution fine -o "$out/$task-candidates.json"

echo
echo "== holdfast bench --tasks $task --sizes fine (operation graph, search, baseline)"
"$holdfast" bench --scenes "$(dirname "$scene")" --tasks "$task" --sizes fine --repeat 1 --show-plan \
  --json "$out/$task-bench.json" --markdown "$out/$task-bench.md"
echo
echo "Results: $out/<task>-plan.json (or <task>-plan.incomplete.json), <task>-plan-stats.json,"
echo "         <task>-verify.json, <task>-plan-render/ (open viewer.html in a browser) for"
echo "         $task and stool;"
echo "         $out/$task-candidates.json, $out/$task-bench.json, $out/$task-bench.md"
