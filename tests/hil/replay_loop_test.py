#!/usr/bin/env python3
"""The whole loop, real processes: a simulated bundle -> armap-replay -> armapd -> recorded bundle,
at the given speeds. Checks (issue 9, end-to-end tests 1 and 3):
  - armap-replay exits 0: every lidar payload (in order per lidar), every IMU byte and every
    time-server CAN frame it sent is in the daemon's recording;
  - the recording passes `armap-bundle check` (the capture-bundle spec) and is `clean`;
  - the online pose stream's ATE against ground truth is within the offline odometry's ATE on
    the recording + 1 cm.
Run inside a private network namespace (tests/daemon/run_in_netns.sh)."""
import json
import os
import sys

from hil_common import ate_m, check, cleanup, run, scratch, simulate, tool

speeds = sys.argv[1:] or ["1", "4"]
work = scratch("hil-replay")
try:
    bundle = simulate(os.path.join(work, "office"), seed=11, duration_s=12)
    truth = os.path.join(bundle, "ground_truth", "trajectory.tum")
    for speed in speeds:
        rec = os.path.join(work, f"rec-{speed}x")
        p = run([tool("armap-replay"), bundle, "--with-daemon", "--record", rec, "--speed", speed,
                 "--daemon", tool("armapd")], check=False)
        print(p.stdout)
        print(p.stderr, file=sys.stderr)
        check(p.returncode == 0, f"{speed}x: armap-replay found everything it sent in the recording")
        run([tool("armap-bundle"), "check", rec])
        with open(os.path.join(rec, "manifest.json")) as f:
            m = json.load(f)
        check(m["closing_state"] == "clean", f"{speed}x: the recording is closed clean")
        # The pose log is listed as it is on disk: the daemon's last poses were written before the close.
        pose_log = os.path.join(rec, "online_trajectory.tum")
        with open(pose_log) as f:
            poses = sum(1 for line in f if line.strip() and not line.startswith("#"))
        listed = m["files"]["online_trajectory.tum"]
        check(listed == {"bytes": os.path.getsize(pose_log), "records": poses},
              f"{speed}x: online_trajectory.tum listed as on disk ({listed}, {poses} poses, "
              f"{os.path.getsize(pose_log)} bytes)")
        online = ate_m(truth, os.path.join(rec, "online_trajectory.tum"))
        odom = os.path.join(work, f"odom-{speed}x")
        run([tool("armap-odom"), rec, "-o", odom, "--no-map", "--quiet"])
        offline = ate_m(truth, os.path.join(odom, "trajectory.tum"))
        print(f"{speed}x: ATE online {online * 100:.2f} cm, offline on the recording {offline * 100:.2f} cm")
        check(online <= offline + 0.01, f"{speed}x: online ATE within the offline figure + 1 cm")
finally:
    cleanup(work)
