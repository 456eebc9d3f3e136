#!/usr/bin/env python3
"""armapd's figures under replay (docs/daemon.md "Figures"): a simulated office bundle played by
armap-replay --with-daemon at each speed, the daemon's own end-of-run summary read back:
  - drops anywhere (kernel, rings, recorder) and whether everything sent was recorded;
  - latency from the kernel receive time of a sweep's newest datagram to its pose on DDS, p50/p99,
    and from the measurement of the sweep's last point (its TST through the host-TST model);
  - the host-TST model's drift and residual;
  - daemon CPU (user + system over wall) and its largest resident set;
  - with --soak, resident memory sampled every few seconds over the whole run (flat or not).
usage: daemon_replay_bench.py [--build DIR] [--duration S] [--speeds 1,2,4,5] [--soak] [--keep DIR]"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("--build", default=os.path.join(os.path.dirname(__file__), "..", "..", "build"))
ap.add_argument("--duration", type=float, default=60.0, help="seconds of simulated office")
ap.add_argument("--speeds", default="1,2,4,5,6,8")
ap.add_argument("--seed", type=int, default=21)
ap.add_argument("--soak", action="store_true", help="sample the daemon's resident memory during each run")
ap.add_argument("--keep", help="keep the bundle and recordings in this folder")
args = ap.parse_args()
tools = os.path.join(os.path.abspath(args.build), "tools")
work = args.keep or tempfile.mkdtemp(prefix="daemon-bench-")
os.makedirs(work, exist_ok=True)
bundle = os.path.join(work, f"office-{int(args.duration)}s")
if not os.path.exists(os.path.join(bundle, "manifest.json")):
    subprocess.run([os.path.join(tools, "armap-sim"), "--scene", "office", "--seed", str(args.seed), "--duration",
                    str(args.duration), "--out", bundle, "--no-map", "--quiet"], check=True)


def rss_sampler(samples, stop):
    pid = None
    while not stop.is_set():
        if pid is None:
            p = subprocess.run(["pgrep", "-n", "-x", "armapd"], capture_output=True, text=True)
            pid = p.stdout.strip() or None
        if pid:
            try:
                with open(f"/proc/{pid}/status") as f:
                    for line in f:
                        if line.startswith("VmRSS:"):
                            samples.append((time.monotonic(), int(line.split()[1]) / 1024.0))
            except FileNotFoundError:
                pid = None
        stop.wait(5.0 if args.soak else 1.0)


rows = []
for speed in args.speeds.split(","):
    rec = os.path.join(work, f"rec-{speed}x")
    shutil.rmtree(rec, ignore_errors=True)
    samples, stop = [], threading.Event()
    sampler = threading.Thread(target=rss_sampler, args=(samples, stop))
    sampler.start()
    t0 = time.monotonic()
    p = subprocess.run([os.path.join(tools, "armap-replay"), bundle, "--with-daemon", "--record", rec, "--speed", speed,
                        "--daemon", os.path.join(tools, "armapd")], capture_output=True, text=True)
    wall = time.monotonic() - t0
    stop.set()
    sampler.join()
    out = p.stdout + p.stderr
    drops = sum(int(n) for n in re.findall(r"(?:kernel|pipeline|recorder|poses|imu pipeline|can pipeline) (\d+)",
                                           out.split("summary: drops:")[-1].split("\n")[0])) if "summary: drops:" in out else -1
    lat = re.search(r"pose latency p50 ([\d.]+) ms, p99 ([\d.]+) ms, max ([\d.]+) ms", out)
    measured = re.search(r"from the last point's measurement \(host-TST model\) p50 ([\d.]+) ms, p99 ([\d.]+) ms", out)
    host_clock = re.search(r"host clock vs TST: drift ([-\d.]+) ppm, lower-envelope residual ([\d.]+) us rms", out)
    cpu = re.search(r"\(([\d.]+) cores\), max resident (\d+) MB", out)
    rss = [mb for _, mb in samples]
    row = {
        "speed": speed, "recorded_all": p.returncode == 0, "drops": drops,
        "p50": float(lat.group(1)) if lat else float("nan"), "p99": float(lat.group(2)) if lat else float("nan"),
        "max": float(lat.group(3)) if lat else float("nan"),
        "m50": float(measured.group(1)) if measured else float("nan"),
        "m99": float(measured.group(2)) if measured else float("nan"),
        "drift": float(host_clock.group(1)) if host_clock else float("nan"),
        "residual": float(host_clock.group(2)) if host_clock else float("nan"),
        "cores": float(cpu.group(1)) if cpu else float("nan"), "max_rss": int(cpu.group(2)) if cpu else -1,
        "rss_first": rss[len(rss) // 10] if rss else float("nan"), "rss_last": rss[-1] if rss else float("nan"),
        "wall": wall,
    }
    rows.append(row)
    if p.returncode != 0:
        print(out[-3000:], file=sys.stderr)
    print(f"{speed:>5}x  recorded all: {'yes' if row['recorded_all'] else 'NO '}  drops {row['drops']:5d}  "
          f"latency p50 {row['p50']:6.1f} p99 {row['p99']:6.1f} max {row['max']:6.1f} ms  "
          f"from measurement p50 {row['m50']:6.1f} p99 {row['m99']:6.1f} ms  "
          f"host vs TST {row['drift']:+.2f} ppm, {row['residual']:.1f} us rms  "
          f"cpu {row['cores']:.2f} cores  rss max {row['max_rss']} MB "
          f"(at 10 % of the run {row['rss_first']:.0f}, at the end {row['rss_last']:.0f})  wall {wall:.0f} s", flush=True)
best = [r["speed"] for r in rows if r["recorded_all"] and r["drops"] == 0]
print("highest speed with zero drops and everything recorded:", best[-1] + "x" if best else "none")
if not args.keep:
    shutil.rmtree(work, ignore_errors=True)
