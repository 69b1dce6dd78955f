#!/bin/bash
# A late-joining reader gets every latched Plan; a killed and restarted client gets them again.
# Run inside netns.sh. Usage: late_joiner.sh PEER WORKDIR
set -u
peer=$1; work=$2
mkdir -p "$work"; rm -f "$work"/late_*.log
fail() { echo "late_joiner: FAIL: $*" >&2; for f in "$work"/late_*.log; do echo "== $f"; cat "$f"; done >&2; kill "$pub" 2>/dev/null; exit 1; }

"$peer" publish --plans 3 --hold-s 60 > "$work/late_pub.log" 2>&1 &
pub=$!
for _ in $(seq 100); do grep -q "plans published: 3" "$work/late_pub.log" && break; sleep 0.1; done
grep -q "plans published: 3" "$work/late_pub.log" || fail "publisher did not publish"
sleep 0.5  # the reader is created well after the plans were written

"$peer" subscribe-plans --plans 3 --timeout-s 10 > "$work/late_sub1.log" 2>&1 || fail "late joiner"

# A client that is killed while subscribed, then restarted, gets the current plans again.
"$peer" subscribe-plans --plans 4 --timeout-s 30 > "$work/late_killed.log" 2>&1 &
victim=$!
sleep 1
kill -9 "$victim"; wait "$victim" 2>/dev/null
"$peer" subscribe-plans --plans 3 --timeout-s 10 > "$work/late_sub2.log" 2>&1 || fail "restarted client"
grep -c " ok " "$work/late_killed.log" | grep -q 3 || fail "killed client had not received the 3 plans"

kill "$pub"; wait "$pub" 2>/dev/null
echo "late_joiner: ok"; cat "$work/late_sub1.log" "$work/late_sub2.log"
