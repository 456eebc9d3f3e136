#!/usr/bin/env python3
"""armapd under systemd's notify protocol, with tests/daemon/fake_notify_manager.py as PID 1:
READY=1 once the sensors are configured, WATCHDOG=1 while every stage makes progress, STOPPING=1
on SIGTERM, exit 0. Also run while a replay feeds it, so the watchdog is kicked under load. Run
inside a private network namespace (tests/daemon/run_in_netns.sh)."""
import os
import subprocess

from hil_common import add_rig_addresses, check, cleanup, derive_rig, run, scratch, simulate, tool

work = scratch("hil-notify")
try:
    bundle = simulate(os.path.join(work, "office"), seed=14, duration_s=8)
    rig = derive_rig(bundle, work)
    add_rig_addresses(rig)
    manager = os.path.join(os.environ["ARMAP_SOURCE_DIR"], "tests", "daemon", "fake_notify_manager.py")
    replay = subprocess.Popen([tool("armap-replay"), bundle, "--rig", rig, "--quiet"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # WatchdogSec=1s: kicks every 0.5 s, so 6 s of run give about 12; 6 asked for.
    p = run(["/usr/bin/python3", manager, "--watchdog-usec", "1000000", "--expect-ready-within", "10",
             "--min-watchdogs", "6", "--run-seconds", "6", "--",
             tool("armapd"), "--rig", rig, "--record", os.path.join(work, "scans", "s"), "--no-dds"],
            check=False, timeout=120)
    print(p.stdout)
    print(p.stderr)
    replay.kill()
    replay.wait()
    check(p.returncode == 0, "READY, WATCHDOG and STOPPING arrive in order and armapd exits 0")
finally:
    cleanup(work)
