#!/usr/bin/env python3
"""The operator's pad against the real daemon, three processes (issue 9, end-to-end test 2):
armap-replay plays a simulated bundle into armapd (started by the replay), and armap-pad, in a
third process, sees the daemon's state, health and poses, and takes a capture whose result comes
back with its TST, pose and lens statuses and lands in the recording with the very bytes of the lens
images the simulator rendered for the bundle's first capture. Run inside a private network
namespace (tests/daemon/run_in_netns.sh); the rig's addresses go on its loopback so all three share it."""
import json
import os
import subprocess
import time

from hil_common import (add_rig_addresses, check, cleanup, derive_rig, manifest, run, scratch, simulate, tool,
                        wait_for)

work = scratch("hil-pad")
replay = None
try:
    bundle = simulate(os.path.join(work, "office"), seed=13, duration_s=14)
    with open(os.path.join(bundle, "camera", "captures.jsonl")) as f:
        simulated = [json.loads(line) for line in f]
    check(len(simulated) > 0 and simulated[0]["status"] == "ok" and len(simulated[0]["files"]) == 4,
          "the simulated bundle has captures with their four lens images")
    add_rig_addresses(derive_rig(bundle, work))
    # Fast DDS discovers by multicast on its defaults: allow it on this namespace's loopback.
    run(["ip", "link", "set", "lo", "multicast", "on"])
    rec = os.path.join(work, "rec")
    replay = subprocess.Popen([tool("armap-replay"), bundle, "--with-daemon", "--record", rec, "--quiet",
                               "--daemon", tool("armapd")], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wait_for(lambda: os.path.exists(os.path.join(rec, "online_trajectory.tum")) and
             sum(1 for _ in open(os.path.join(rec, "online_trajectory.tum"))) > 20, 60, "the first poses")

    state = json.loads(run([tool("armap-pad"), "state", "--json"]).stdout)["state"]
    print(json.dumps(state, indent=1))
    check(state["session"] == "RECORDING" and state["bundle_path"] == rec, "the pad sees the recording session")
    check(len(state["lidars"]) == 2 and all(l["packets_per_s"] > 500 and l["sync"] == "SYNCED" for l in state["lidars"]),
          "the pad sees both lidars streaming, synced")
    check(state["imu"]["state"] == "MEASURING" and state["imu"]["samples_per_s"] > 50, "the pad sees the IMU measuring")
    check(state["odometry"]["sweeps"] > 10 and state["odometry"]["lost"] == 0, "the pad sees the odometry tracking")
    check(all(l["drops"][k] == 0 for l in state["lidars"] for k in l["drops"]), "no drops anywhere")

    watch = run([tool("armap-pad"), "watch", "--duration-s", "1.5", "--lines"]).stdout
    print(watch)
    check(watch.count("session=RECORDING") >= 3, "armap-pad watch prints the state as it comes")

    # A second DDS implementation reads the same state topic from the same IDL (Fast DDS,
    # tests/interop/fastdds): the messages and QoS are standard, not Cyclone's own.
    reader = os.path.join(os.environ["ARMAP_BINARY_DIR"], "tests", "interop", "fastdds", "fastdds_state_reader")
    if os.path.exists(reader):
        profile = os.path.join(os.environ["ARMAP_SOURCE_DIR"], "tests", "interop", "fastdds",
                               "fastdds_loopback_profile.xml")
        env = dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=profile)
        fast = json.loads(run([reader, "--timeout-s", "20"], timeout=60, env=env).stdout)
        check(fast["rig_name"] == "backpack-01" and fast["seq"] > 0 and len(fast["lidars"]) == 2,
              f"Fast DDS reads the daemon's state (seq {fast['seq']}, {len(fast['lidars'])} lidars)")
    else:
        print("Fast DDS reader not built (libfastrtps-dev / fastddsgen missing at configure time): not checked")

    cap = run([tool("armap-pad"), "capture"], check=False)
    print(cap.stdout, cap.stderr)
    check(cap.returncode == 0, "a capture round-trips ok")
    out, _ = replay.communicate(timeout=120)
    print(out)
    check(replay.returncode == 0, "armap-replay found everything it sent in the recording")
    with open(os.path.join(rec, "camera", "captures.jsonl")) as f:
        captures = [json.loads(line) for line in f]
    check(len(captures) == 1 and captures[0]["status"] == "ok" and len(captures[0]["files"]) == 4,
          f"the capture is in the recording with its four images ({captures})")
    check(all(os.path.getsize(os.path.join(rec, p)) > 0 for p in captures[0]["files"]), "its images are on disk")

    def image_bytes(bundle_dir, rel):
        with open(os.path.join(bundle_dir, rel), "rb") as img:
            return img.read()

    # The replay serves the bundle's first capture for the daemon's first trigger: the recorder
    # stored what the simulator rendered, byte for byte (under the daemon's capture id).
    check([os.path.basename(p) for p in captures[0]["files"]] == [os.path.basename(p) for p in simulated[0]["files"]],
          "the recording names the same lens images")
    check(all(image_bytes(rec, r) == image_bytes(bundle, s) for r, s in zip(captures[0]["files"], simulated[0]["files"])),
          "the recorded lens images are the simulator's, byte for byte")
    check(captures[0]["tst_us"] > 0, "the capture has its shutter TST")
    check(manifest(rec)["closing_state"] == "clean", "the recording is closed clean")
finally:
    if replay and replay.poll() is None:
        replay.kill()
    cleanup(work)
