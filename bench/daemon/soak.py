#!/usr/bin/env python3
"""Soak (issue 12): a long simulated walk replayed into armapd at a fast speed with field faults at
random times, as real processes (armap-replay --with-daemon, armap-pad watch --jsonl over DDS).
Reported:
  - the daemon's resident memory, open file descriptors and threads sampled every 2 s, with the
    least-squares slope over the run after the first minute (per hour of wall time);
  - drops (every drop counter of the pad's state) outside the injected faults' windows;
  - pose latency p50/p99 in the first and the last five simulated minutes (the pad's PoseSample
    latency_ms);
  - the replay's verdict: the daemon ran and exited 0, everything sent was recorded.
Run it in a network namespace of its own (tests/daemon/run_in_netns.sh), e.g.
    tests/daemon/run_in_netns.sh /usr/bin/python3 bench/daemon/soak.py --minutes 30 --speed 4
usage: soak.py [--build DIR] [--minutes M] [--speed X] [--faults N] [--seed S] [--keep DIR] [--json FILE]"""
import argparse
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "hil"))

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--build", default=os.path.join(os.path.dirname(__file__), "..", "..", "build"))
ap.add_argument("--minutes", type=float, default=30.0, help="simulated minutes of office walk")
ap.add_argument("--speed", type=float, default=4.0, help="replay speed (the highest zero-drop one with faults: docs/faults.md)")
ap.add_argument("--faults", type=int, default=24, help="faults at random times")
ap.add_argument("--seed", type=int, default=22)
ap.add_argument("--keep", help="keep the bundle, recording and logs in this folder")
ap.add_argument("--json", help="write the figures here")
args = ap.parse_args()
os.environ.setdefault("ARMAP_BINARY_DIR", os.path.abspath(args.build))
from hil_common import add_rig_addresses, derive_rig, tool  # noqa: E402

# Faults the soak draws from: ones a replay at speed can inject without stopping the walk for long
# (each lasts at most a few recorded seconds).
KINDS = ["lidar_loss@{t}:for=2", "lidar_reorder@{t}:for=2", "lidar_duplicate@{t}:for=2",
         "lidar_corrupt@{t}:for=2,how=random", "lidar_foreign@{t}:for=2", "lidar_silent@{t}:for=4,lidar=lidar_t",
         "lidar_clock_step@{t}:for=3", "imu_garbage@{t}:bytes=200", "imu_bad_checksum@{t}:count=3",
         "imu_unplug@{t}:for=2", "imu_mute@{t}:for=2", "imu_reboot@{t}", "pps_loss@{t}", "pulse_loss@{t}",
         "pps_stop@{t}:for=5", "can_gone@{t}:for=3"]
# A fault's window plus this much after it is where its drops are expected (the daemon catching up).
FAULT_TAIL_S = 5.0

work = args.keep or tempfile.mkdtemp(prefix="soak-")
os.makedirs(work, exist_ok=True)
bundle = os.path.join(work, f"office-{int(args.minutes)}min")
if not os.path.exists(os.path.join(bundle, "manifest.json")):
    t0 = time.monotonic()
    subprocess.run([tool("armap-sim"), "--scene", "office", "--seed", str(args.seed), "--duration",
                    str(args.minutes * 60), "--out", bundle, "--no-map", "--quiet"], check=True)
    print(f"simulated {args.minutes:.0f} min in {time.monotonic() - t0:.0f} s", flush=True)
add_rig_addresses(derive_rig(bundle, work))

rng = random.Random(args.seed)
span = args.minutes * 60
times = sorted(rng.uniform(30, span - 30) for _ in range(args.faults))
faults = [rng.choice(KINDS).format(t=round(t, 1)) for t in times]
fault_file = os.path.join(work, "faults.txt")
with open(fault_file, "w") as f:
    f.write("# soak: random faults (seed %d)\n" % args.seed + "\n".join(faults) + "\n")

samples = []  # (wall s, rss MB, fds, threads)
stop = threading.Event()


def sampler():
    pid = None
    t0 = time.monotonic()
    while not stop.is_set():
        if pid is None:
            p = subprocess.run(["pgrep", "-n", "-x", "armapd"], capture_output=True, text=True)
            pid = p.stdout.strip() or None
        if pid:
            try:
                rss = threads = None
                with open(f"/proc/{pid}/status") as f:
                    for line in f:
                        if line.startswith("VmRSS:"):
                            rss = int(line.split()[1]) / 1024.0
                        elif line.startswith("Threads:"):
                            threads = int(line.split()[1])
                fds = len(os.listdir(f"/proc/{pid}/fd"))
                samples.append((time.monotonic() - t0, rss, fds, threads))
            except (FileNotFoundError, ProcessLookupError):
                pid = None
        stop.wait(2.0)


def slope_per_hour(points):
    """Least-squares slope of (t s, v) per hour, after the first minute."""
    pts = [(t, v) for t, v in points if t > 60 and v is not None]
    if len(pts) < 3:
        return None
    n = len(pts)
    mt = sum(t for t, _ in pts) / n
    mv = sum(v for _, v in pts) / n
    den = sum((t - mt) ** 2 for t, _ in pts)
    return sum((t - mt) * (v - mv) for t, v in pts) / den * 3600 if den > 0 else None


def quantile(values, q):
    if not values:
        return None
    v = sorted(values)
    return v[min(len(v) - 1, int(q * len(v)))]


watch_log = os.path.join(work, "pad.jsonl")
watch = subprocess.Popen([tool("armap-pad"), "watch", "--jsonl"], stdout=open(watch_log, "w"), stderr=subprocess.DEVNULL)
threading.Thread(target=sampler, daemon=True).start()
rec = os.path.join(work, "rec")
shutil.rmtree(rec, ignore_errors=True)
t_start = time.monotonic()
replay = subprocess.run([tool("armap-replay"), bundle, "--with-daemon", "--record", rec, "--quiet", "--json",
                         "--daemon", tool("armapd"), "--speed", str(args.speed), "--faults", fault_file],
                        capture_output=True, text=True)
wall = time.monotonic() - t_start
stop.set()
time.sleep(0.5)
watch.terminate()
watch.wait(timeout=10)
with open(os.path.join(work, "replay.log"), "w") as f:
    f.write(replay.stderr)
report = json.loads(replay.stdout)

windows = [(f["began_host_ns"], f["ended_host_ns"] + FAULT_TAIL_S * 1e9) for f in report["faults"] if f["began"]]
in_fault = lambda ns: any(a <= ns <= b for a, b in windows)  # noqa: E731
states, poses = [], []
with open(watch_log) as f:
    for line in f:
        j = json.loads(line)
        if "pose" in j:
            poses.append(j)
        elif "guidance" in j:
            states.append(j)


def drops_of(s):
    return sum(v for lidar in s["lidars"] for v in lidar["drops"].values())


drops_outside = 0
for a, b in zip(states, states[1:]):
    grew = drops_of(b) - drops_of(a)
    if grew > 0 and not in_fault(b["received_host_ns"]):
        drops_outside += grew
first_ns = poses[0]["received_host_ns"] if poses else 0
last_ns = poses[-1]["received_host_ns"] if poses else 0
five_min_wall_ns = 300e9 / args.speed
first5 = [p["pose"]["latency_ms"] for p in poses if p["received_host_ns"] <= first_ns + five_min_wall_ns]
last5 = [p["pose"]["latency_ms"] for p in poses if p["received_host_ns"] >= last_ns - five_min_wall_ns]
# The same away from the faults: an IMU outage makes the front end wait for IMU coverage of a sweep
# (its timeout), which is the fault's cost, not the daemon ageing.
first5_clear = [p["pose"]["latency_ms"] for p in poses
                if p["received_host_ns"] <= first_ns + five_min_wall_ns and not in_fault(p["received_host_ns"])]
last5_clear = [p["pose"]["latency_ms"] for p in poses
               if p["received_host_ns"] >= last_ns - five_min_wall_ns and not in_fault(p["received_host_ns"])]
with open(os.path.join(work, "samples.json"), "w") as f:
    json.dump({"rss_fds_threads": samples, "faults": report["faults"]}, f)
figures = {
    "simulated_minutes": args.minutes, "speed": args.speed, "wall_s": round(wall, 1),
    "faults": len(report["faults"]), "replay_ok": report["ok"],
    "daemon_exit": report.get("daemon", {}).get("exit_description"),
    "recording_ok": report.get("recording", {}).get("ok"),
    "rss_mb": {"first": samples[0][1] if samples else None, "last": samples[-1][1] if samples else None,
               "max": max((s[1] for s in samples if s[1]), default=None),
               "slope_mb_per_h": slope_per_hour([(s[0], s[1]) for s in samples])},
    "fds": {"min": min((s[2] for s in samples), default=None), "max": max((s[2] for s in samples), default=None),
            "slope_per_h": slope_per_hour([(s[0], s[2]) for s in samples])},
    "threads": {"min": min((s[3] for s in samples), default=None), "max": max((s[3] for s in samples), default=None),
                "slope_per_h": slope_per_hour([(s[0], s[3]) for s in samples])},
    "drops_outside_faults": drops_outside,
    "pose_latency_ms": {"first5_p50": quantile(first5, 0.5), "first5_p99": quantile(first5, 0.99),
                        "last5_p50": quantile(last5, 0.5), "last5_p99": quantile(last5, 0.99), "poses": len(poses),
                        "first5_p99_outside_faults": quantile(first5_clear, 0.99),
                        "last5_p99_outside_faults": quantile(last5_clear, 0.99)},
}
print(json.dumps(figures, indent=1))
if args.json:
    with open(args.json, "w") as f:
        json.dump(figures, f, indent=1)
if not args.keep:
    shutil.rmtree(work, ignore_errors=True)
sys.exit(0 if report["ok"] and drops_outside == 0 else 1)
