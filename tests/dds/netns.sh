#!/bin/sh
# Runs a command inside a private network namespace in which only the loopback interface exists
# and is up, so DDS traffic cannot leave the machine (issue 7's network rule). As root this is
# `unshare -n`; otherwise a user namespace maps the caller to root first (`unshare -rn`).
# Usage: netns.sh COMMAND [ARGS...]
set -eu
if [ "${HOLDFAST_IN_NETNS:-}" != 1 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    exec unshare -n env HOLDFAST_IN_NETNS=1 "$0" "$@"
  else
    exec unshare -rn env HOLDFAST_IN_NETNS=1 "$0" "$@"
  fi
fi
ip link set lo up
unset CYCLONEDDS_URI  # the programs under test choose the loopback configuration themselves
exec "$@"
