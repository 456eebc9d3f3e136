#!/usr/bin/env bash
# run_in_netns.sh [--multicast] COMMAND [ARG...]
# Runs a command in a network namespace of its own, with only a loopback that is up. DDS tests
# run in it so their discovery never leaves this machine's loopback and two test runs never
# meet. The loopback is not multicast-capable, so Cyclone discovers by unicast (architecture.md
# §3); --multicast switches multicast on for it, which Fast DDS's default discovery needs.
# Needs root or unprivileged user namespaces; when unshare is refused this fails loudly (exit 1),
# it never skips: a DDS test that did not run must not look like one that passed.
set -euo pipefail
multicast=off
if [[ "${1:-}" == --multicast ]]; then
  multicast=on
  shift
fi
if (($# == 0)); then
  echo "usage: run_in_netns.sh [--multicast] COMMAND [ARG...]" >&2
  exit 2
fi
# As root a plain network namespace; otherwise map the user to root in a user namespace first.
unshare_args=(--net)
if [[ $(id -u) -ne 0 ]]; then unshare_args=(--user --map-root-user --net); fi
if ! unshare "${unshare_args[@]}" true 2>/dev/null; then
  echo "run_in_netns.sh: 'unshare ${unshare_args[*]}' is refused here (not root, user namespaces disabled" \
       "or a container without CAP_SYS_ADMIN); the DDS tests need a private network namespace." >&2
  exit 1
fi
exec unshare "${unshare_args[@]}" bash -c "ip link set lo up && ip link set lo multicast $multicast && exec \"\$@\"" \
  run_in_netns "$@"
