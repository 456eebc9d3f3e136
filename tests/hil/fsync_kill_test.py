#!/usr/bin/env python3
"""SIGKILL of armapd while its recorder is inside fsync (issue 12, host faults): the next start
recovers the bundle to its last complete record, and the recovered bundle passes the spec check.

To catch the recorder in the act, the disk is made slow (hil_common.SlowDisk: ext4 on a loop device
with a blkio write throttle, as hil_slow_disk), so each fsync takes long; the test reads the
recorder thread's current system call from /proc/PID/task/TID/syscall and sends SIGKILL the moment
it is fsync or fdatasync. Repeated on three sessions, each killed in a different fsync. Where the
kernel has no loop devices or no blkio throttle the test says so and exits 77 (ctest: skipped)."""
import os
import signal
import subprocess
import sys
import time

from hil_common import (SlowDisk, add_rig_addresses, check, cleanup, derive_rig, manifest, run, scratch, simulate,
                        thread_id, tool)

SYS_FSYNC, SYS_FDATASYNC = 74, 75  # x86_64
if os.uname().machine != "x86_64":
    print(f"fsync_kill_test: the system call numbers here are x86_64's, not {os.uname().machine}'s")
    sys.exit(77)


def current_syscall(pid, tid):
    try:
        with open(f"/proc/{pid}/task/{tid}/syscall") as f:
            first = f.read().split()[0]
    except (FileNotFoundError, IndexError, ProcessLookupError):
        return None
    return int(first) if first.lstrip("-").isdigit() else None


work = scratch("hil-fsync-kill")
disk = SlowDisk(work)
procs = []
try:
    if not disk.available():
        print("fsync_kill_test: " + disk.why)
        sys.exit(77)
    disk.throttle(1_000_000)  # half of what the lidars bring: every fsync waits on the device
    bundle = simulate(os.path.join(work, "office"), seed=17, duration_s=40)
    rig = derive_rig(bundle, work, **{"daemon.bundle_root": disk.path, "daemon.min_free_disk_mb": 50})
    add_rig_addresses(rig)
    log = open(os.path.join(work, "armapd.log"), "w+")
    replay = subprocess.Popen([tool("armap-replay"), bundle, "--rig", rig, "--quiet"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    procs.append(replay)
    sessions = []
    for k in range(3):
        rec = os.path.join(disk.path, f"session{k}")
        # The first start recovers nothing; each later one recovers the session killed before it.
        daemon = subprocess.Popen([tool("armapd"), "--rig", rig, "--record", rec, "--no-dds"], stdout=log,
                                  stderr=subprocess.STDOUT, preexec_fn=disk.enter)
        procs.append(daemon)
        time.sleep(2.0)  # recording, a few fsyncs done
        tid = None
        deadline = time.monotonic() + 20
        caught = None
        while time.monotonic() < deadline and caught is None and daemon.poll() is None:
            tid = tid or thread_id(daemon.pid, "recorder")
            if tid and current_syscall(daemon.pid, tid) in (SYS_FSYNC, SYS_FDATASYNC):
                daemon.send_signal(signal.SIGKILL)
                caught = time.monotonic()
            time.sleep(0.0005)
        daemon.wait(timeout=30)
        check(caught is not None, f"session {k}: SIGKILL while the recorder thread {tid} was in fsync")
        check(manifest(rec)["closing_state"] == "recording", f"session {k}: its manifest still says recording")
        sessions.append(rec)
    replay.kill()
    replay.wait()

    # The disk is fast again (an unplugged-and-back battery, a restart by systemd): the next start
    # recovers the last killed session; each earlier one was recovered by the start after it.
    disk.throttle(0)
    daemon = subprocess.Popen([tool("armapd"), "--rig", rig, "--no-dds"], stdout=log, stderr=subprocess.STDOUT)
    procs.append(daemon)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and any(manifest(r)["closing_state"] != "recovered" for r in sessions):
        time.sleep(0.2)
    daemon.send_signal(signal.SIGTERM)
    daemon.wait(timeout=30)
    for k, rec in enumerate(sessions):
        m = manifest(rec)
        counts = {name: f["records"] for name, f in m["files"].items()}
        print(f"session {k}: {m['closing_state']}, {counts}")
        check(m["closing_state"] == "recovered", f"session {k} is recovered")
        check(counts["lidar.pcap"] > 0 and counts["can.log"] > 0, f"session {k} holds what reached the disk")
        p = run([tool("armap-bundle"), "check", rec], check=False)
        print(p.stdout[-600:])
        check(p.returncode == 0, f"session {k}: the recovered bundle passes armap-bundle check")
    log.seek(0)
    out = log.read()
    check(out.count("recovered after an interrupted session") >= 3,
          "each start said it recovered the interrupted session")
finally:
    for p in procs:
        if p.poll() is None:
            p.kill()
            p.wait()
    disk.remove()
    cleanup(work)
