#!/bin/bash
# Interop with the REAL publisher: `holdfast serve` plans a request (and runs the dynamic check,
# streaming ExecutionState); an independent Fast DDS subscriber receives the Plan and the state
# stream. The plan it decoded must equal, field by field, the plan.json the server wrote in the
# same run (read back by plan_io); the stream must be complete and in order (the server's count)
# with valid indices. A second Fast DDS subscriber joining after the request finished gets the
# latched plan and checks it itself. Run inside netns.sh.
# MODE real: `holdfast serve` with the real planner and check (exit 77 = skipped when the
# planner finds no plan for SCENE); MODE fake: `holdfast_dds_peer serve-fake` (the same
# PlanServer, hand-built plan and state stream).
# Usage: fastdds_serve_interop.sh MODE HOLDFAST CLIENT PEER FASTDDS_SUBSCRIBER PROFILE.xml WORKDIR SCENES_DIR SCENE CANDIDATES RATE_HZ
set -u
mode=$1; holdfast=$2; client=$3; peer=$4; fast=$5; profile=$6; work=$7/fdserve_$1; scenes=$8; scene=$9; candidates=${10}; rate=${11}
dir="$work/fdserve"
mkdir -p "$dir"; rm -f "$dir"/* "$work"/fdserve_*.log
fail() { echo "fastdds_serve_interop: FAIL: $*" >&2; for f in "$work"/fdserve_*.log; do echo "== $f"; cat "$f"; done >&2; kill "$srv" "$sub" 2>/dev/null; exit 1; }

mkdir -p "$work"
if [ "$mode" = real ]; then
  "$holdfast" serve --loopback --plans-dir "$dir" --scenes "$scenes" > "$work/fdserve_server.log" 2>&1 &
else
  "$peer" serve-fake --dir "$scenes" --plans-dir "$dir" --states 3000 > "$work/fdserve_server.log" 2>&1 &
fi
srv=$!
sub=
for _ in $(seq 100); do grep -q "serve: ready" "$work/fdserve_server.log" && break; sleep 0.1; done
grep -q "serve: ready" "$work/fdserve_server.log" || fail "server not ready"

# Fast DDS 2.9 (Debian's libfastrtps) frees its RTPSReader with the wrong size in its own
# destructor, which AddressSanitizer reports as new-delete-type-mismatch when the subscriber exits
# (sanitizer build only); that one check is off for the Fast DDS process, nowhere else.
fast_env="ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}new_delete_type_mismatch=0"
# --idle-s 30: the dynamic check streams in bursts (a phase's samples after its simulation),
# seconds apart on a loaded machine.
env "$fast_env" "$fast" "$profile" --plans 1 --expect-dir "$dir" --state-id fd-1 --idle-s 30 --no-wall-clock --timeout 600 \
  > "$work/fdserve_sub.log" 2>&1 &
sub=$!
for _ in $(seq 100); do grep -q "fastdds: ready" "$work/fdserve_sub.log" && break; sleep 0.1; done
sleep 2  # discovery of the server's writers

"$client" --loopback --id fd-1 --scene "$scene" --resolution coarse --candidates "$candidates" --seed 5 \
  --verify --rate "$rate" --every 50 --timeout 600 > "$work/fdserve_client.log" 2>&1
code=$?
if [ $code -eq 1 ] && [ "$mode" = real ] && grep -q "^status failed .*\(no_feasible_sequence\|operation_impossible\|budget_exhausted\)" "$work/fdserve_client.log"; then
  kill "$sub" 2>/dev/null; wait "$sub" 2>/dev/null
  kill -TERM "$srv"; wait "$srv" || fail "server exit code after SIGTERM"
  echo "fastdds_serve_interop: SKIPPED: the planner found no plan for $scene:"
  grep "^status failed" "$work/fdserve_client.log"
  exit 77
fi
[ $code -eq 0 ] || [ $code -eq 1 ] || fail "client exit code $code"
grep -q "^plan fd-1" "$work/fdserve_client.log" || fail "client got no plan"
wait "$sub" || fail "Fast DDS subscriber"
sub=

# The server's count of streamed states, the Cyclone client's and the Fast DDS subscriber's agree.
n_server=$(grep -o "verify: [A-Za-z]*, [0-9]* states" "$work/fdserve_server.log" | grep -o "[0-9]* states" | grep -o "[0-9]*")
n_fast=$(grep -o "and [0-9]* states received" "$work/fdserve_sub.log" | grep -o "[0-9]*")
n_client=$(grep -o "states received: [0-9]*" "$work/fdserve_client.log" | grep -o "[0-9]*$")
[ -n "$n_server" ] && [ "$n_server" -gt 0 ] || fail "the server streamed no states"
[ "$n_server" = "$n_fast" ] || fail "Fast DDS got $n_fast of $n_server states"
[ "$n_server" = "$n_client" ] || fail "the Cyclone client got $n_client of $n_server states"

# The plan Fast DDS decoded against the plan.json of this run.
"$peer" expect-plan-json --file "$dir/fd-1.json" --id fd-1 --dir "$dir" > "$work/fdserve_expect.log" 2>&1 \
  || fail "reading plan.json"
"$peer" compare-dumps --file "$dir/fd-1.fastdds.txt" --expect "$dir/fd-1.txt" > "$work/fdserve_compare.log" 2>&1 \
  || fail "Fast DDS plan differs from plan.json"

# A late Fast DDS joiner gets the latched plan and compares it itself.
rm -f "$dir/fd-1.fastdds.txt"
env "$fast_env" "$fast" "$profile" --plans 1 --expect-dir "$dir" --timeout 30 > "$work/fdserve_late.log" 2>&1 || fail "late Fast DDS joiner"
grep -q "fastdds: plan fd-1 ok" "$work/fdserve_late.log" || fail "late joiner did not compare"

kill -TERM "$srv"; wait "$srv" || fail "server exit code"
echo "fastdds_serve_interop: ok ($n_server states)"
cat "$work/fdserve_server.log" "$work/fdserve_sub.log" "$work/fdserve_compare.log" "$work/fdserve_late.log"
