#!/usr/bin/env python3
"""A disk that fills during a session (issue 9, bad input): the recorder closes the bundle clean
once free space falls under daemon.min_free_disk_mb, says so, and the bundle passes the spec check
with everything recorded up to then. The disk is a small tmpfs in a mount namespace of the test's
own (ctest runs it under `unshare -m` inside tests/daemon/run_in_netns.sh)."""
import os
import signal
import subprocess
import time

from hil_common import add_rig_addresses, check, cleanup, derive_rig, manifest, run, scratch, simulate, tool, wait_for

work = scratch("hil-full-disk")
small = os.path.join(work, "small")
procs = []
try:
    bundle = simulate(os.path.join(work, "office"), seed=15, duration_s=40)
    os.makedirs(small)
    run(["mount", "-t", "tmpfs", "-o", "size=96m", "tmpfs", small])
    rig = derive_rig(bundle, work, **{"daemon.bundle_root": small, "daemon.min_free_disk_mb": 40})
    add_rig_addresses(rig)
    rec = os.path.join(small, "session")
    log = open(os.path.join(work, "armapd.log"), "w+")
    daemon = subprocess.Popen([tool("armapd"), "--rig", rig, "--record", rec, "--no-dds"], stdout=log,
                              stderr=subprocess.STDOUT)
    procs.append(daemon)
    replay = subprocess.Popen([tool("armap-replay"), bundle, "--rig", rig, "--quiet", "--speed", "4"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    procs.append(replay)
    wait_for(lambda: manifest(rec)["closing_state"] == "clean" if os.path.exists(os.path.join(rec, "manifest.json"))
             else False, 60, "the recorder to close the bundle for lack of space")
    replay.wait(timeout=60)
    daemon.send_signal(signal.SIGTERM)
    daemon.wait(timeout=30)
    log.seek(0)
    out = log.read()
    print(out)
    check(daemon.returncode == 0, "armapd carried on and stopped cleanly")
    check("under the rig's limit of 40 MB: closing the bundle" in out, "the daemon says why it closed the bundle")
    run([tool("armap-bundle"), "check", rec])
    files = manifest(rec)["files"]
    total = sum(f["bytes"] for f in files.values())
    # Free space is read once a second: at 4x (~10 MB/s) the bundle may pass the limit by up to
    # 10 MB before it is closed, never reach the end of the disk (96 MB).
    check(40 << 20 < total < (96 - 40 + 10) << 20,
          f"the bundle holds what fitted above the limit, and the disk never filled ({total >> 20} MB of 96)")
finally:
    for p in procs:
        if p.poll() is None:
            p.kill()
    subprocess.run(["umount", small], capture_output=True)
    cleanup(work)
