#!/usr/bin/env python3
"""Fast DDS decodes the daemon's state as Cyclone wrote it (run by ctest in a network namespace
with multicast on its loopback: run_in_netns.sh --multicast).

usage: fastdds_state_test.py DDS_FAKE_DAEMON FASTDDS_STATE_READER

Two ways of meeting: Cyclone on its defaults (multicast discovery, as Fast DDS's defaults) and
Cyclone pinned to the loopback as armap-pad --interface lo pins it (unicast to 127.0.0.1, no
multicast: Fast DDS must find it by Cyclone's unicast announcements). Both start the reader a
second after the daemon, so what it gets is the transient-local history: the latest sample.
"""
import json
import subprocess
import sys
import time

# armap.idl enumerator values: GuidanceFlag DISK_LOW, LidarSync SYNCED, ImuState MEASURING.
DISK_LOW, SYNCED, MEASURING = 6, 0, 1


def check(daemon_exe, reader_exe, domain, pinned):
    args = [daemon_exe, "--domain", str(domain), "--rate-hz", "5", "--flag", "DISK_LOW"]
    if pinned:
        args += ["--interface", "lo"]
    daemon = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        time.sleep(1.0)
        r = subprocess.run([reader_exe, "--domain", str(domain), "--timeout-s", "20"],
                           capture_output=True, text=True, timeout=60)
    finally:
        daemon.terminate()
        daemon_out, _ = daemon.communicate(timeout=10)
    how = "pinned to lo" if pinned else "defaults"
    if r.returncode != 0:
        return [f"{how}: fastdds_state_reader exit {r.returncode}: {r.stderr.strip()}\n"
                f"daemon said: {daemon_out.strip()}"]
    s = json.loads(r.stdout)
    problems = []
    expect = [
        (s["rig_name"] == "backpack-01", f"rig_name {s['rig_name']!r}"),
        (s["seq"] > 0, f"seq {s['seq']}"),
        (s["seq"] >= 3, f"seq {s['seq']}: a late joiner gets the latest, not the first"),
        ([l["id"] for l in s["lidars"]] == ["lidar_h", "lidar_t"], f"lidars {s['lidars']}"),
        (all(l["sync"] == SYNCED and l["packets_per_s"] == 754.0 for l in s["lidars"]), f"lidars {s['lidars']}"),
        (s["imu"]["state"] == MEASURING and s["imu"]["samples_per_s"] == 100.0, f"imu {s['imu']}"),
        (s["time_sync"] == {"gnss_locked": True, "satellites": 11}, f"time_sync {s['time_sync']}"),
        (s["disk_free_bytes"] == 200 << 30, f"disk_free_bytes {s['disk_free_bytes']}"),
        (len(s["guidance"]) == 1 and s["guidance"][0]["flag"] == DISK_LOW
         and s["guidance"][0]["reason"] == "fake daemon raises DISK_LOW", f"guidance {s['guidance']}"),
    ]
    problems += [f"{how}: {what}" for ok, what in expect if not ok]
    if not problems:
        print(f"{how}: Fast DDS decoded seq {s['seq']} of {s['rig_name']}: "
              f"{len(s['lidars'])} lidars, guidance {s['guidance'][0]['reason']!r}")
    return problems


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    problems = check(sys.argv[1], sys.argv[2], 21, pinned=False) + check(sys.argv[1], sys.argv[2], 22, pinned=True)
    for p in problems:
        print("FAIL", p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
