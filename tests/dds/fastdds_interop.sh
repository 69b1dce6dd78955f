#!/bin/bash
# Interop: an independent Fast DDS subscriber (types from holdfast's IDL via fastddsgen -cs)
# joins after holdfast's publisher has latched its Plans, then receives a reliable
# ExecutionState stream; it checks every decoded field. Run inside netns.sh.
# Usage: fastdds_interop.sh PEER FASTDDS_SUBSCRIBER PROFILE.xml WORKDIR PLANS STATES
set -u
peer=$1; fast=$2; profile=$3; work=$4; plans=$5; states=$6
mkdir -p "$work/interop"; rm -f "$work"/interop_*.log "$work"/interop/*
fail() { echo "fastdds_interop: FAIL: $*" >&2; for f in "$work"/interop_*.log; do echo "== $f"; cat "$f"; done >&2; kill "$pub" 2>/dev/null; exit 1; }

"$peer" publish --plans "$plans" --states "$states" --state-readers 1 --timeout-s 60 --hold-s 30 \
  > "$work/interop_pub.log" 2>&1 &
pub=$!
for _ in $(seq 100); do grep -q "plans published" "$work/interop_pub.log" && break; sleep 0.1; done
grep -q "plans published" "$work/interop_pub.log" || fail "publisher did not publish"
sleep 0.5  # the Fast DDS reader joins late: the Plans must come from the durability service

# The expected plans, as "path value" lines (tests/dds/plan_dump.hpp) from holdfast's own types.
"$peer" expect-synthetic --plans "$plans" --dir "$work/interop" || fail "writing the expected plans"
# Fast DDS 2.9 (Debian's libfastrtps) frees its RTPSReader with the wrong size in its own
# destructor, which AddressSanitizer reports as new-delete-type-mismatch when the subscriber exits
# (sanitizer build only); that one check is off for the Fast DDS process, nowhere else.
fast_env="ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}new_delete_type_mismatch=0"
env "$fast_env" "$fast" "$profile" --plans "$plans" --states "$states" --synthetic --expect-dir "$work/interop" \
  --timeout 60 > "$work/interop_sub.log" 2>&1 || fail "Fast DDS subscriber"
[ "$(grep -c "fastdds: plan plan-[0-9]* ok" "$work/interop_sub.log")" = "$plans" ] || fail "plans not compared"
for _ in $(seq 100); do grep -q "states published and acknowledged" "$work/interop_pub.log" && break; sleep 0.1; done
grep -q "states published and acknowledged" "$work/interop_pub.log" || fail "publisher did not finish"
kill "$pub"; wait "$pub" 2>/dev/null
echo "fastdds_interop: ok"; cat "$work/interop_pub.log" "$work/interop_sub.log"
