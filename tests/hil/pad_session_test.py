#!/usr/bin/env python3
"""Sessions started and stopped from the pad against the real daemon (no sensor data needed):
START answers with the bundle's folder and the state says RECORDING; the same request id again is
answered the same without a second session; STOP closes the bundle clean; CAPTURE without a
session is refused with the reason (exit 1). Also: a time-server transport that cannot be opened
stops armapd at start with its name. Run inside a private network namespace."""
import json
import os
import signal
import subprocess
import time

from hil_common import check, cleanup, derive_rig, manifest, run, scratch, simulate, tool, wait_for

work = scratch("hil-pad-session")
daemon = None
try:
    bundle = simulate(os.path.join(work, "office"), seed=16, duration_s=2)
    rig = derive_rig(bundle, work, **{"lidars.0.lidar_ip": "127.0.1.1", "lidars.0.host_ip": "127.0.0.1",
                                      "lidars.1.lidar_ip": "127.0.1.2", "lidars.1.host_ip": "127.0.0.1"})
    daemon = subprocess.Popen([tool("armapd"), "--rig", rig], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True)
    pad = [tool("armap-pad")]
    state = json.loads(run(pad + ["state", "--json"]).stdout)["state"]
    check(state["session"] == "IDLE", "no session before START")
    # No sensor sends anything: after the start's grace the pad names each silent link.
    time.sleep(3.5)
    flags = {g["flag"] for g in json.loads(run(pad + ["state", "--json"]).stdout)["state"]["guidance"]}
    check({"LIDAR_SILENT", "IMU_GONE", "TIME_SERVER_SILENT"} <= flags, f"the pad is told what is silent ({flags})")

    started = run(pad + ["start", "--name", "walk-1", "--request-id", "41"], check=False)
    print(started.stdout, started.stderr)
    folder = os.path.join(work, "scans", "walk-1")
    check(started.returncode == 0 and folder in started.stdout, "START answers ok with the bundle's folder")
    again = run(pad + ["start", "--name", "walk-1", "--request-id", "41"], check=False)
    check(again.returncode == 0 and again.stdout == started.stdout,
          "the same request id is answered the same, not acted on twice")
    other = run(pad + ["start", "--name", "walk-2"], check=False)
    check(other.returncode == 1 and "already recording" in other.stdout + other.stderr,
          "a second START while recording is refused with the reason")
    wait_for(lambda: json.loads(run(pad + ["state", "--json"]).stdout)["state"]["session"] == "RECORDING", 10,
             "the state to say RECORDING")

    stopped = run(pad + ["stop"], check=False)
    print(stopped.stdout, stopped.stderr)
    check(stopped.returncode == 0 and "closed clean" in stopped.stdout, "STOP closes the session")
    check(manifest(folder)["closing_state"] == "clean", "the bundle is clean")
    check(not os.path.exists(os.path.join(work, "scans", "walk-2")), "the refused START made no folder")
    refused = run(pad + ["capture"], check=False)
    print(refused.stdout, refused.stderr)
    check(refused.returncode == 1 and "not recording" in refused.stdout + refused.stderr,
          "CAPTURE without a session is refused with the reason")
    daemon.send_signal(signal.SIGTERM)
    out, _ = daemon.communicate(timeout=30)
    check(daemon.returncode == 0, "armapd stops cleanly")

    no_can = derive_rig(bundle, work, name="socketcan.yaml", **{
        "time_server.transport": "socketcan", "time_server.can_interface": "armapcan9",
        "lidars.0.lidar_ip": "127.0.1.1", "lidars.0.host_ip": "127.0.0.1",
        "lidars.1.lidar_ip": "127.0.1.2", "lidars.1.host_ip": "127.0.0.1"})
    p = run([tool("armapd"), "--rig", no_can, "--no-dds"], check=False, timeout=30)
    print(p.stderr)
    check(p.returncode == 1 and "armapcan9" in p.stderr, "a CAN transport that cannot be opened is named at start")
finally:
    if daemon and daemon.poll() is None:
        daemon.kill()
    cleanup(work)
