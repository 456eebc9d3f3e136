#!/usr/bin/env python3
"""systemd's watchdog in practice (issue 12): the odometry thread of a recording armapd freezes, its
keep-alives stop, the watchdog kills it, the service restarts and the new daemon recovers the
interrupted bundle.

The test plays systemd's part for the unit (systemd/armapd.service: Type=notify, WatchdogSec=,
Restart=on-failure, RestartSec=2s): a notify socket with WATCHDOG_USEC, and when no WATCHDOG=1 came
for WATCHDOG_USEC it sends SIGABRT (systemd's WatchdogSignal), then SIGKILL after a while
(TimeoutAbortSec), waits RestartSec and starts the daemon again with the unit's command line. The
freeze is real and from outside: the `pipeline` thread (the odometry's) is stopped alone with
ptrace (PTRACE_SEIZE + PTRACE_INTERRUPT on its thread id), while armap-replay keeps feeding the
daemon, so every other thread runs on and only the pipeline's heartbeat stops.
Run inside a private network namespace (tests/daemon/run_in_netns.sh)."""
import ctypes
import json
import os
import resource
import select
import signal
import subprocess
import sys
import time

from hil_common import add_rig_addresses, check, cleanup, derive_rig, manifest, run, scratch, simulate, thread_id, tool

sys.path.insert(0, os.path.join(os.environ["ARMAP_SOURCE_DIR"], "tests", "daemon"))
from fake_notify_manager import bind_socket, receive_all  # noqa: E402

WATCHDOG_S = 2.0        # WatchdogSec of this run (the unit's is 5 s: the same logic, slower)
ABORT_TIMEOUT_S = 5.0   # SIGABRT -> SIGKILL (TimeoutAbortSec)
RESTART_S = 2.0         # RestartSec
PTRACE_DETACH, PTRACE_SEIZE, PTRACE_INTERRUPT = 17, 0x4206, 0x4207
WALL = 0x40000000  # __WALL: wait for a thread of another process that this one traces
libc = ctypes.CDLL(None, use_errno=True)
libc.ptrace.argtypes = [ctypes.c_long, ctypes.c_long, ctypes.c_void_p, ctypes.c_void_p]


def ptrace(request, tid):
    if libc.ptrace(request, tid, None, None) != 0:
        raise OSError(ctypes.get_errno(), f"ptrace({request:#x}, {tid})")


def no_core():
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))  # systemd-coredump's business, not the test's


def start_daemon(command, address, log):
    env = dict(os.environ, NOTIFY_SOCKET=address, WATCHDOG_USEC=str(int(WATCHDOG_S * 1e6)))
    wrapped = ["/bin/sh", "-c", 'WATCHDOG_PID=$$ exec "$@"', "sh"] + command
    return subprocess.Popen(wrapped, env=env, stdout=log, stderr=subprocess.STDOUT, preexec_fn=no_core)


def wait_for_message(sock, start, messages, what, timeout_s, after=0.0):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        select.select([sock], [], [], 0.02)
        receive_all(sock, start, messages)
        hit = next((t for t, _, lines in messages if what in lines and t >= after), None)
        if hit is not None:
            return hit
    return None


work = scratch("hil-watchdog")
procs = []
try:
    bundle = simulate(os.path.join(work, "office"), seed=41, duration_s=30)
    rig = derive_rig(bundle, work)
    add_rig_addresses(rig)
    rec = os.path.join(work, "scans", "walk")
    log_path = os.path.join(work, "armapd.log")
    log = open(log_path, "w")
    sock, address = bind_socket(False, work)
    start = time.monotonic()
    messages = []
    replay = subprocess.Popen([tool("armap-replay"), bundle, "--rig", rig, "--quiet"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    procs.append(replay)
    daemon = start_daemon([tool("armapd"), "--rig", rig, "--record", rec, "--no-dds"], address, log)
    procs.append(daemon)
    ready = wait_for_message(sock, start, messages, "READY=1", 20)
    check(ready is not None, f"READY=1 ({ready:.2f} s)" if ready else "READY=1")
    kicks = wait_for_message(sock, start, messages, "WATCHDOG=1", 10, after=ready + 4.0)
    check(kicks is not None, "the daemon kicks the watchdog while it records")
    pid = daemon.pid
    check(manifest(rec)["closing_state"] == "recording", "a session is recording")

    tid = thread_id(pid, "pipeline")
    check(tid is not None, "armapd has its pipeline thread")
    ptrace(PTRACE_SEIZE, tid)
    ptrace(PTRACE_INTERRUPT, tid)
    os.waitpid(tid, WALL)  # the stop is asynchronous: wait until the thread is in it
    frozen_at = time.monotonic() - start
    with open(f"/proc/{pid}/task/{tid}/stat") as f:
        state = f.read().rsplit(")", 1)[1].split()[0]
    print(f"froze the pipeline thread {tid} at {frozen_at:.2f} s (state {state})")
    check(state in ("t", "T"), "the pipeline thread is stopped, the others run")

    # systemd's watchdog: no keep-alive for WatchdogSec -> SIGABRT, then SIGKILL.
    aborted_at = None
    while daemon.poll() is None:
        select.select([sock], [], [], 0.02)
        receive_all(sock, start, messages)
        now = time.monotonic() - start
        last_kick = max(t for t, _, lines in messages if "WATCHDOG=1" in lines or "READY=1" in lines)
        if aborted_at is None and now - last_kick > WATCHDOG_S:
            aborted_at = now
            print(f"watchdog: no WATCHDOG=1 for {now - last_kick:.2f} s (last at {last_kick:.2f} s): SIGABRT")
            ptrace(PTRACE_DETACH, tid)  # a tracer leaving its tracee stopped would hold the signal
            os.kill(pid, signal.SIGABRT)
        if aborted_at is not None and now - aborted_at > ABORT_TIMEOUT_S:
            print("watchdog: still alive after SIGABRT: SIGKILL")
            os.kill(pid, signal.SIGKILL)
        if now - frozen_at > 60:
            break
    daemon.wait(timeout=30)
    kicks_after_freeze = [t for t, _, lines in messages if "WATCHDOG=1" in lines and t > frozen_at + 0.05]
    last_kick = max(t for t, _, lines in messages if "WATCHDOG=1" in lines)
    print(f"last WATCHDOG=1 {last_kick - frozen_at:+.2f} s from the freeze; killed by signal {-daemon.returncode}")
    check(aborted_at is not None, "the keep-alives stopped and the watchdog fired")
    check(len(kicks_after_freeze) <= 1, f"at most the one kick already due after the freeze ({len(kicks_after_freeze)})")
    # The daemon kicks every WatchdogSec / 2 when every heartbeat advanced since the previous kick:
    # a freeze right after a check is still kicked once, so systemd's limit comes at most
    # 1.5 x WatchdogSec after it (plus scheduling).
    check(aborted_at - frozen_at <= 1.5 * WATCHDOG_S + 0.5,
          f"the watchdog fired {aborted_at - frozen_at:.2f} s after the freeze (at most 1.5 x WatchdogSec + 0.5 s)")
    check(daemon.returncode in (-signal.SIGABRT, -signal.SIGKILL), "the daemon was killed by the watchdog")
    check(manifest(rec)["closing_state"] == "recording", "the killed session's manifest still says recording")

    # Restart=on-failure, RestartSec: the unit's command line, no session asked for.
    time.sleep(RESTART_S)
    restart_at = time.monotonic() - start
    daemon = start_daemon([tool("armapd"), "--rig", rig, "--no-dds"], address, log)
    procs.append(daemon)
    ready2 = wait_for_message(sock, start, messages, "READY=1", 20, after=restart_at)
    check(ready2 is not None, "the restarted daemon is READY")
    print(f"restarted at {restart_at:.2f} s, READY=1 {ready2 - restart_at:.2f} s later")
    m = manifest(rec)
    check(m["closing_state"] == "recovered", "the restarted daemon recovered the interrupted bundle")
    counts = {k: v["records"] for k, v in m["files"].items()}
    print("recovered:", json.dumps(counts))
    check(counts["lidar.pcap"] > 1000 and counts["can.log"] > 100 and counts["imu.xbus"] > 100,
          "the recovered bundle holds what was recorded before the kill")
    bundle_check = run([tool("armap-bundle"), "check", rec], check=False)
    print(bundle_check.stdout[-2000:])
    check(bundle_check.returncode == 0, "the recovered bundle passes armap-bundle check")
    daemon.send_signal(signal.SIGTERM)
    daemon.wait(timeout=30)
    check(daemon.returncode == 0, "the restarted daemon stops cleanly")
    log.close()
finally:
    for p in procs:
        if p.poll() is None:
            p.kill()
            p.wait()
    cleanup(work)
