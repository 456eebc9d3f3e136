#!/usr/bin/env python3
"""A disk that cannot keep up (issue 9): the recorder's fsync is throttled to 400 KB/s while the
lidars bring ~2 MB/s. The pad shows DISK_TOO_SLOW while the recorder is still blocked in its fsync
(the DDS thread reads the rings' fill itself), the log says so, the daemon keeps running, and once
the disk is fast again the bundle closes clean and passes the spec check.

The slow disk is real: an ext4 image on a loop device, mounted in a mount namespace of the test's
own (ctest runs it under `unshare -m` inside tests/daemon/run_in_netns.sh), with the kernel's
blkio write throttle (cgroup v1) on that device for the daemon's cgroup. Where the kernel has no
loop devices or no blkio throttle the test says so and exits 77 (ctest: skipped)."""
import json
import os
import signal
import subprocess
import sys
import time

from hil_common import SlowDisk, add_rig_addresses, check, cleanup, derive_rig, manifest, run, scratch, simulate, tool

work = scratch("hil-slow-disk")
disk = SlowDisk(work)
procs = []
try:
    if not disk.available():
        print("slow_disk_test: " + disk.why)
        sys.exit(77)
    slow = disk.path
    throttle = disk.throttle
    throttle(400_000)
    bundle = simulate(os.path.join(work, "office"), seed=16, duration_s=30)
    rig = derive_rig(bundle, work, **{"daemon.bundle_root": slow, "daemon.min_free_disk_mb": 50})
    add_rig_addresses(rig)
    # The pad's DDS: multicast on this namespace's loopback, as in hil_pad.
    run(["ip", "link", "set", "lo", "multicast", "on"])
    rec = os.path.join(slow, "session")
    log = open(os.path.join(work, "armapd.log"), "w+")

    daemon = subprocess.Popen([tool("armapd"), "--rig", rig, "--record", rec], stdout=log, stderr=subprocess.STDOUT,
                              preexec_fn=disk.enter)
    procs.append(daemon)
    replay = subprocess.Popen([tool("armap-replay"), bundle, "--rig", rig, "--quiet"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    procs.append(replay)
    started = time.monotonic()
    flagged_after = None
    reason = ""
    while time.monotonic() - started < 28 and flagged_after is None:
        p = run([tool("armap-pad"), "state", "--json"], check=False, timeout=20)
        if p.returncode == 0:
            state = json.loads(p.stdout)["state"]
            print(f"{time.monotonic() - started:5.1f} s: {state['session']}, recorder backlog "
                  f"{state.get('recorder', {}).get('backlog_fraction', '?')}, guidance "
                  f"{[g['flag'] for g in state['guidance']]}", flush=True)
            for g in state["guidance"]:
                if g["flag"] == "DISK_TOO_SLOW":
                    flagged_after = time.monotonic() - started
                    reason = g["reason"]
        time.sleep(0.5)
    if flagged_after is None:
        log.seek(0)
        print(log.read())
    check(flagged_after is not None, "the pad shows DISK_TOO_SLOW while the disk cannot keep up")
    print(f"DISK_TOO_SLOW on the pad {flagged_after:.1f} s after the replay started: {reason}")
    replay.wait(timeout=120)
    throttle(0)  # the disk is fast again: the backlog drains and the bundle closes
    daemon.send_signal(signal.SIGTERM)
    daemon.wait(timeout=120)
    log.seek(0)
    out = log.read()
    print(out)
    check(daemon.returncode == 0, "armapd carried on and stopped cleanly")
    check("the disk is not keeping up" in out, "the daemon's log says the disk is not keeping up")
    check(manifest(rec)["closing_state"] == "clean", "the bundle is closed clean")
    run([tool("armap-bundle"), "check", rec])
finally:
    for p in procs:
        if p.poll() is None:
            p.kill()
            p.wait()
    disk.remove()
    cleanup(work)
