#!/bin/sh
# run_in_netns.sh "ADDR ADDR ..." PROGRAM [ARGS...]
# Runs a test program in a fresh network namespace of its own, with lo up and each ADDR on lo as a
# /32 (the rig's lidar and host addresses), so the replay's network tests send only inside a
# namespace the test made, never onto the machine's own network. ctest runs the replay's network
# tests through this (RUN_WITH in tests/drivers/replay and tests/tools/armap-replay).
set -eu
addresses=$1
shift
if ! unshare -n true 2>/dev/null; then
  echo "run_in_netns.sh: 'unshare -n' is refused here (it needs CAP_SYS_ADMIN, e.g. root): the replay's" \
       "network tests send only inside a network namespace they make, so they cannot run" >&2
  exit 1
fi
if ! command -v ip >/dev/null 2>&1; then
  echo "run_in_netns.sh: 'ip' (iproute2) is not installed: scripts/install-deps.sh installs it" >&2
  exit 1
fi
exec unshare -n sh -c '
  set -eu
  ip link set lo up
  for a in $1; do ip addr add "$a/32" dev lo; done
  shift
  exec "$@"' run_in_netns "$addresses" "$@"
