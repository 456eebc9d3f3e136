#!/usr/bin/env bash
# run_in_netns.sh [--multicast] [--addresses "ADDR ADDR ..."] [--private-pts] COMMAND [ARG...]
# Runs a command in a network namespace of its own, with only a loopback that is up. DDS tests
# run in it so their discovery never leaves this machine's loopback and two test runs never
# meet. The loopback is not multicast-capable, so Cyclone discovers by unicast (architecture.md
# §3); --multicast switches multicast on for it, which Fast DDS's default discovery needs.
# --addresses puts each ADDR on the loopback as a /32 (the rig's lidar and host addresses), so the
# replay's network tests send only inside the namespace, never onto the machine's own network.
# --private-pts gives the command pseudo-terminals of its own (a mount namespace with a new devpts
# instance on /dev/pts and /dev/ptmx): HIL tests run side by side, and a test whose replay was killed
# leaves its IMU link pointing at /dev/pts/N; when another test's emulator is given that N, the first
# test's next armapd would open and configure the second test's IMU. Where the mount is refused it
# says so and goes on with the shared /dev/pts.
# Needs root or unprivileged user namespaces; when unshare is refused this fails loudly (exit 1),
# it never skips: a network test that did not run must not look like one that passed.
set -euo pipefail
multicast=off
addresses=""
private_pts=off
while (($# > 0)); do
  case "$1" in
    --multicast) multicast=on; shift ;;
    --addresses) addresses="$2"; shift 2 ;;
    --private-pts) private_pts=on; shift ;;
    *) break ;;
  esac
done
if (($# == 0)); then
  echo "usage: run_in_netns.sh [--multicast] [--addresses \"ADDR ...\"] COMMAND [ARG...]" >&2
  exit 2
fi
if ! command -v ip >/dev/null 2>&1; then
  echo "run_in_netns.sh: 'ip' (iproute2) is not installed: scripts/install-deps.sh installs it" >&2
  exit 1
fi
# As root a plain network namespace; otherwise map the user to root in a user namespace first.
unshare_args=(--net)
if [[ $(id -u) -ne 0 ]]; then unshare_args=(--user --map-root-user --net); fi
if [[ $private_pts == on ]]; then unshare_args+=(--mount); fi
if ! unshare "${unshare_args[@]}" true 2>/dev/null; then
  echo "run_in_netns.sh: 'unshare ${unshare_args[*]}' is refused here (not root, user namespaces disabled" \
       "or a container without CAP_SYS_ADMIN); the network tests need a private network namespace." >&2
  exit 1
fi
exec unshare "${unshare_args[@]}" bash -c '
  set -euo pipefail
  ip link set lo up
  ip link set lo multicast "$1"
  for a in $2; do ip addr add "$a/32" dev lo; done
  if [[ $3 == on ]]; then
    if ! { mount -t devpts -o newinstance,ptmxmode=0666,mode=0620 devpts /dev/pts && mount --bind /dev/pts/ptmx /dev/ptmx; }; then
      echo "run_in_netns.sh: no private devpts here (mount refused): the pseudo-terminals are shared" >&2
    fi
  fi
  shift 3
  exec "$@"' run_in_netns "$multicast" "$addresses" "$private_pts" "$@"
