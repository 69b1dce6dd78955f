#!/bin/bash
# A reliable ExecutionState stream of COUNT samples arrives complete and in order in another
# process. Run inside netns.sh. Usage: state_stream.sh PEER WORKDIR COUNT
set -u
peer=$1; work=$2; count=$3
mkdir -p "$work"; rm -f "$work"/stream_*.log
fail() { echo "state_stream: FAIL: $*" >&2; for f in "$work"/stream_*.log; do echo "== $f"; cat "$f"; done >&2; kill "$sub" 2>/dev/null; exit 1; }

"$peer" subscribe-states --states "$count" --timeout-s 60 > "$work/stream_sub.log" 2>&1 &
sub=$!
"$peer" publish --states "$count" --state-readers 1 --timeout-s 60 > "$work/stream_pub.log" 2>&1 \
  || fail "publisher"
wait "$sub" || fail "subscriber"
echo "state_stream: ok"; cat "$work/stream_pub.log" "$work/stream_sub.log"
