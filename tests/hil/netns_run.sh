#!/usr/bin/env bash
# Runs a command in a private network namespace with only its loopback up, so the HIL tests'
# traffic (the rig's lidar addresses, DDS discovery) never reaches the machine's own network.
# Refused namespaces are a failure with the reason, never a silent skip.
set -euo pipefail
if ! unshare -n true 2>/dev/null; then
  echo "netns_run: cannot create a network namespace (unshare -n refused: run as root or with CAP_SYS_ADMIN);" \
       "the HIL tests need one to send from the rig's addresses" >&2
  exit 1
fi
exec unshare -n bash -c 'ip link set lo up && exec "$@"' netns_run "$@"
