#!/usr/bin/env python3
"""armapd's life as real processes, with armap-replay playing a simulated bundle into it
(issue 9, end-to-end test 4 and the bad-input cases):
  - SIGTERM mid-session leaves a `clean` bundle that passes `armap-bundle check`;
  - SIGKILL mid-session leaves a `recording` bundle that the next start recovers to its last
    complete record, marked `recovered`, with what was received before the last fsync in it;
  - a second armapd on the same ports is refused, naming the port;
  - a rig file with an error is refused with file:line: key;
  - --record into a folder that is not empty is refused at the start, naming the folder;
  - an IMU that never answers its configuration: the daemon retries, says so, and keeps recording
    the lidars;
  - a CAN transport that is gone mid-session (the UNIX socket's file removed, as a USB CAN adapter
    unplugged): the daemon says so, opens it again, and every frame that reached it is recorded.
Run inside a private network namespace (tests/daemon/run_in_netns.sh)."""
import json
import os
import signal
import socket
import subprocess
import time

from hil_common import (add_rig_addresses, check, cleanup, derive_rig, manifest, run, scratch, simulate,
                        tool, wait_for)

work = scratch("hil-lifecycle")
procs = []


def start(args, **kw):
    print("+ (background)", " ".join(args), flush=True)
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    procs.append(p)
    return p


def counts(bundle):
    return {k: v["records"] for k, v in manifest(bundle)["files"].items()}


try:
    bundle = simulate(os.path.join(work, "office"), seed=12, duration_s=10)
    rig = derive_rig(bundle, work)
    add_rig_addresses(rig)

    # SIGTERM mid-session: clean. Meanwhile a stranger sends to the lidar port: counted, ignored.
    rec = os.path.join(work, "scans", "term")
    daemon = start([tool("armapd"), "--rig", rig, "--record", rec, "--no-dds"])
    replay = start([tool("armap-replay"), bundle, "--rig", rig, "--quiet"])
    time.sleep(2)
    stranger = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    stranger.bind(("127.0.0.77", 6699))
    for _ in range(5):
        stranger.sendto(b"\x55\xaa\x05\x0a" + bytes(1244), ("192.168.1.102", 6699))
    stranger.close()
    time.sleep(3)
    daemon.send_signal(signal.SIGTERM)
    out, _ = daemon.communicate(timeout=30)
    print(out)
    check(daemon.returncode == 0, "SIGTERM: armapd exits 0")
    check("foreign senders 5" in out, "datagrams from an address not in the rig are counted and ignored")
    check(manifest(rec)["closing_state"] == "clean", "SIGTERM: the bundle is clean")
    run([tool("armap-bundle"), "check", rec])
    c = counts(rec)
    check(c["lidar.pcap"] > 3000 and c["can.log"] > 300 and c["imu.xbus"] > 250,
          f"SIGTERM: lidar, CAN and IMU were recorded ({c})")
    replay.wait(timeout=60)

    # SIGKILL mid-session: the next start recovers the bundle.
    rec = os.path.join(work, "scans", "kill")
    daemon = start([tool("armapd"), "--rig", rig, "--record", rec, "--no-dds"])
    replay = start([tool("armap-replay"), bundle, "--rig", rig, "--quiet"])
    wait_for(lambda: os.path.exists(os.path.join(rec, "can.log")) and os.path.getsize(os.path.join(rec, "can.log")) > 0,
             20, "the first CAN frames on disk")
    first_frame = time.monotonic()
    time.sleep(5)
    killed_at = time.monotonic()
    daemon.send_signal(signal.SIGKILL)
    daemon.wait(timeout=10)
    replay.kill()
    replay.wait()
    check(manifest(rec)["closing_state"] == "recording", "SIGKILL: the manifest still says recording")
    daemon = start([tool("armapd"), "--rig", rig, "--no-dds"])
    wait_for(lambda: manifest(rec)["closing_state"] != "recording", 20, "the recovery at the next start")
    daemon.send_signal(signal.SIGTERM)
    out, _ = daemon.communicate(timeout=30)
    print(out)
    check("recovered after an interrupted session" in out, "SIGKILL: the next start says it recovered the bundle")
    check(manifest(rec)["closing_state"] == "recovered", "SIGKILL: the bundle is marked recovered")
    c = counts(rec)
    # fsync every second: everything received up to a second before the kill is on disk. The time
    # server sends ~102 frames/s (rig.md); 0.5 s more of margin for the first frame's own delay.
    expected_can = int(102 * (killed_at - first_frame - 1.5))
    check(c["can.log"] >= expected_can, f"SIGKILL: {c['can.log']} CAN frames kept, at least {expected_can} expected")
    check(c["lidar.pcap"] >= 15 * expected_can, f"SIGKILL: {c['lidar.pcap']} datagrams kept")
    run([tool("armap-bundle"), "check", rec])

    # A second daemon on the same ports.
    first = start([tool("armapd"), "--rig", rig, "--no-dds"])
    time.sleep(1.0)
    second = run([tool("armapd"), "--rig", rig, "--no-dds"], check=False, timeout=30)
    print(second.stderr)
    check(second.returncode == 1 and "in use by another process" in second.stderr,
          "a second armapd is refused, naming the port")
    first.send_signal(signal.SIGTERM)
    first.communicate(timeout=30)
    check(first.returncode == 0, "the first armapd carried on and stopped cleanly")

    # A rig file with an error.
    with open(rig) as f:
        text = f.read()
    bad = os.path.join(work, "bad.yaml")
    with open(bad, "w") as f:
        f.write(text.replace("msop_port: 6699", "msop_port: 66999"))
    p = run([tool("armapd"), "--rig", bad, "--no-dds"], check=False, timeout=30)
    print(p.stderr)
    check(p.returncode == 1 and "bad.yaml:" in p.stderr and "msop_port" in p.stderr,
          "a rig file error is refused with file:line: key")

    # --record into a folder that cannot be a bundle: refused at the start, naming the folder,
    # not a daemon that runs on idle while the operator believes it records.
    taken = os.path.join(work, "taken")
    os.makedirs(taken)
    with open(os.path.join(taken, "notes.txt"), "w") as f:
        f.write("not a bundle\n")
    p = run([tool("armapd"), "--rig", rig, "--no-dds", "--record", taken], check=False, timeout=30)
    print(p.stderr)
    check(p.returncode == 1 and f"--record {taken}:" in p.stderr and "cannot start a bundle" in p.stderr,
          "--record into a folder with files in it is refused, naming the folder")
    check(os.listdir(taken) == ["notes.txt"], "the refused folder is left as it was")

    # An IMU that never answers: retried, reported, lidars still recorded.
    silent_rig = derive_rig(bundle, work, name="silent.yaml", **{"imu.device": os.path.join(work, "silent-imu")})
    emulator = start([tool("armap-mti3-emulator"), "--link", os.path.join(work, "silent-imu"), "--silent"])
    wait_for(lambda: os.path.exists(os.path.join(work, "silent-imu")), 10, "the silent emulator's pty")
    rec = os.path.join(work, "scans", "no-imu")
    daemon = start([tool("armapd"), "--rig", silent_rig, "--record", rec, "--no-dds"])
    # The replay's own emulator sits at rig.yaml's path, which this daemon does not open.
    replay = run([tool("armap-replay"), bundle, "--rig", rig, "--quiet", "--imu-timeout", "1", "--speed", "2"],
                 check=False, timeout=120)
    daemon.send_signal(signal.SIGTERM)
    out, _ = daemon.communicate(timeout=30)
    print(out)
    emulator.terminate()
    check(daemon.returncode == 0, "silent IMU: armapd ran and stopped cleanly")
    check("IMU" in out and ("timeout" in out or "failed" in out), "silent IMU: the daemon says the IMU does not answer")
    c = counts(rec)
    check(c["lidar.pcap"] > 10000 and c["imu.xbus"] == 0, f"silent IMU: the lidars were recorded ({c})")

    # The CAN transport gone mid-session: its socket file removed under the running daemon.
    can_sock = os.path.join(work, "can.sock")
    file_rig = derive_rig(bundle, work, name="file-can.yaml", **{"time_server.unix_address": can_sock,
                                                                 "time_server.unix_peer_address": os.path.join(work, "ts.sock")})
    rec = os.path.join(work, "scans", "can-gone")
    daemon = start([tool("armapd"), "--rig", file_rig, "--record", rec, "--no-dds"])
    wait_for(lambda: os.path.exists(can_sock), 20, "the daemon's CAN socket")
    replay = start([tool("armap-replay"), bundle, "--rig", file_rig, "--quiet", "--json"])
    wait_for(lambda: os.path.exists(os.path.join(rec, "can.log")) and os.path.getsize(os.path.join(rec, "can.log")) > 2000,
             30, "the first CAN frames recorded")
    time.sleep(1)
    os.unlink(can_sock)  # the replayer's time server now sends into nothing until the daemon binds again
    gone_at = time.monotonic()
    wait_for(lambda: os.path.exists(can_sock), 10, "the daemon's CAN socket bound again")
    print(f"CAN socket back after {time.monotonic() - gone_at:.2f} s", flush=True)
    replay_out, _ = replay.communicate(timeout=120)
    daemon.send_signal(signal.SIGTERM)
    out, _ = daemon.communicate(timeout=30)
    print(out)
    check(replay.returncode == 0, "CAN gone: the replay went on through the gap")
    sent = json.loads(replay_out)["can"]["frames"]
    check("CAN transport can0: no frame for 1 s: closed and opened again" in out,
          "CAN gone: the daemon says its CAN transport was reopened")
    c = counts(rec)
    check(c["can.log"] == sent, f"CAN gone: every frame that got through is recorded ({c['can.log']} of {sent} sent)")
    check(c["can.log"] > 900, f"CAN gone: the frames after the gap were recorded too ({c['can.log']})")
finally:
    for p in procs:
        if p.poll() is None:
            p.kill()
    cleanup(work)
