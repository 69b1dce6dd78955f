#!/bin/bash
# `holdfast serve` and the example client (examples/03_dds_client.cpp) in separate processes:
# four malformed requests get failed statuses naming the key and the server keeps serving (and,
# with the real planner, a request whose time budget runs out is told so); a
# good request gets progress, the plan and done; a reader that joins late gets the latched
# plan (checked field by field against the plan.json the server wrote); a client killed with
# SIGKILL while subscribed, then restarted, gets the current plan again; SIGTERM stops the
# server cleanly (exit 0). Run inside netns.sh.
# MODE real: the server is `holdfast serve` (HOLDFAST = the program) with the real planner;
# when the planner finds no plan for SCENE the plan checks cannot run and the script exits 77
# (CTest: skipped) after the other checks passed. MODE fake: the server is
# `holdfast_dds_peer serve-fake` (the same holdfast::dds::PlanServer with hand-built plans).
# Usage: serve_client.sh MODE HOLDFAST CLIENT PEER WORKDIR SCENES_DIR SCENE CANDIDATES
set -u
mode=$1; holdfast=$2; client=$3; peer=$4; work=$5/serve_$1; scenes=$6; scene=$7; candidates=$8
mkdir -p "$work/serve_plans"; rm -f "$work"/serve_*.log "$work"/serve_plans/*
fail() { echo "serve_client: FAIL: $*" >&2; for f in "$work"/serve_*.log; do echo "== $f"; cat "$f"; done >&2; kill "$srv" 2>/dev/null; exit 1; }

if [ "$mode" = real ]; then
  "$holdfast" serve --loopback --plans-dir "$work/serve_plans" --scenes "$scenes" > "$work/serve_server.log" 2>&1 &
else
  "$peer" serve-fake --dir "$scenes" --plans-dir "$work/serve_plans" > "$work/serve_server.log" 2>&1 &
fi
srv=$!
for _ in $(seq 100); do grep -q "serve: ready" "$work/serve_server.log" && break; sleep 0.1; done
grep -q "serve: ready" "$work/serve_server.log" || fail "server not ready"

# Four malformed requests: each fails with a message naming the key; the server keeps going.
"$client" --loopback --id bad-scene --scene no_such_scene --timeout 30 > "$work/serve_bad1.log" 2>&1
[ $? -eq 1 ] || fail "unknown scene: client exit code"
grep -q "status failed request .*scene_name: 'no_such_scene' is not a known scene" "$work/serve_bad1.log" || fail "unknown scene message"
printf 'object: [unclosed\n' > "$work/serve_bad.yaml"
"$client" --loopback --id bad-yaml --yaml "$work/serve_bad.yaml" --timeout 30 > "$work/serve_bad2.log" 2>&1
[ $? -eq 1 ] || fail "bad YAML: client exit code"
grep -q "status failed request 1.00 bad-yaml.scene_yaml" "$work/serve_bad2.log" || fail "bad YAML message"
"$client" --loopback --id bad-setting --scene "$scene" --resolution ultra --timeout 30 > "$work/serve_bad3.log" 2>&1
[ $? -eq 1 ] || fail "bad setting: client exit code"
grep -q "settings.resolution: 'ultra' is not one of coarse, medium, fine" "$work/serve_bad3.log" || fail "bad setting message"
"$client" --loopback --id bad-budget --scene "$scene" --time-budget -1 --timeout 30 > "$work/serve_bad4.log" 2>&1
[ $? -eq 1 ] || fail "bad budget: client exit code"
grep -q "settings.time_budget_s: -1 must be a finite number > 0 (s)" "$work/serve_bad4.log" || fail "bad budget message"
if [ "$mode" = real ]; then
  # A budget the planner cannot meet: it stops and says so, and the server goes on.
  "$client" --loopback --id tiny-budget --scene "$scene" --resolution coarse --time-budget 1e-6 \
    --timeout 60 > "$work/serve_budget.log" 2>&1
  [ $? -eq 1 ] || fail "tiny budget: client exit code"
  grep -q "^status failed .*budget_exhausted" "$work/serve_budget.log" || fail "tiny budget message"
fi

# A good request.
"$client" --loopback --id good-1 --scene "$scene" --resolution coarse --candidates "$candidates" --seed 3 \
  --timeout 300 > "$work/serve_good.log" 2>&1
code=$?
if [ $code -eq 1 ] && [ "$mode" = real ] && grep -q "^status failed .*\(no_feasible_sequence\|operation_impossible\|budget_exhausted\)" "$work/serve_good.log"; then
  # The planner answered, negatively: the service did its part; the plan checks cannot run.
  "$client" --loopback --id after-no-plan --scene no_such_scene --timeout 30 > "$work/serve_after.log" 2>&1
  [ $? -eq 1 ] || fail "request after the failed plan"
  kill -TERM "$srv"; wait "$srv" || fail "server exit code after SIGTERM"
  echo "serve_client: SKIPPED the plan checks: the planner found no plan for $scene:"
  grep "^status failed" "$work/serve_good.log"
  exit 77
fi
[ $code -eq 0 ] || fail "good request (exit $code)"
grep -q "^status running sample" "$work/serve_good.log" || fail "no progress status"
grep -q "^plan good-1: scene " "$work/serve_good.log" || fail "no plan summary"
grep -q "^status done done 1.00 planned:" "$work/serve_good.log" || fail "no done status"
[ -f "$work/serve_plans/good-1.json" ] || fail "the server wrote no plan.json"

# A late joiner gets the latched plan; every field as in the plan.json the server wrote.
"$peer" expect-plan-json --file "$work/serve_plans/good-1.json" --id good-1 --dir "$work/serve_plans" \
  > "$work/serve_expect.log" 2>&1 || fail "reading plan.json"
"$peer" await-plan --id good-1 --expect "$work/serve_plans/good-1.txt" --timeout-s 20 \
  > "$work/serve_late.log" 2>&1 || fail "late joiner"

# A client killed while subscribed, then restarted, gets the current plan again.
"$client" --loopback --plan-only never-published --timeout 60 > "$work/serve_killed.log" 2>&1 &
victim=$!
sleep 1
kill -9 "$victim"; wait "$victim" 2>/dev/null
"$client" --loopback --plan-only good-1 --timeout 20 > "$work/serve_restarted.log" 2>&1 || fail "restarted client"
grep -q "^plan good-1: scene " "$work/serve_restarted.log" || fail "restarted client: no plan"

# The server still serves after the killed reader, then stops cleanly on SIGTERM.
"$client" --loopback --id after-kill --scene no_such_scene --timeout 30 > "$work/serve_after.log" 2>&1
[ $? -eq 1 ] || fail "request after the killed client"
kill -TERM "$srv"; wait "$srv"; rc=$?
[ $rc -eq 0 ] || fail "server exit code $rc after SIGTERM"
answered=6; [ "$mode" = real ] && answered=7  # the real planner also got the tiny budget
grep -q "serve: stopped after $answered requests" "$work/serve_server.log" ||
  fail "server did not report $answered requests"
echo "serve_client: ok"; cat "$work/serve_server.log" "$work/serve_good.log" "$work/serve_late.log"
