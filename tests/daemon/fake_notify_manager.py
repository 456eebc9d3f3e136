#!/usr/bin/env python3
"""A stand-in for systemd's side of Type=notify, for testing a daemon where PID 1 is not systemd.

    fake_notify_manager.py [--watchdog-usec N] [--expect-ready-within S] [--min-watchdogs K]
                           [--run-seconds R] [--stop-timeout T] [--abstract] -- CMD ARGS...

Runs CMD with NOTIFY_SOCKET (a socket path, or an abstract '@' name with --abstract),
WATCHDOG_USEC and WATCHDOG_PID set as systemd sets them, records every notify message with its
time and sender, sends SIGTERM after --run-seconds, and checks:

  - READY=1 arrives within --expect-ready-within seconds, and before any WATCHDOG=1;
  - at least --min-watchdogs WATCHDOG=1 arrive before SIGTERM;
  - with a watchdog, no gap between keep-alives (READY=1, then each WATCHDOG=1, up to SIGTERM) is
    longer than WATCHDOG_USEC: systemd would have killed the service there (WatchdogSec=);
  - every message comes from the main process (NotifyAccess=main drops the others);
  - STOPPING=1 arrives after SIGTERM;
  - CMD exits with status 0 within --stop-timeout seconds of SIGTERM (else it is killed).

Prints what it saw and one line per check; exits 0 when every check passed, 1 when one failed,
2 on a usage error. Python 3 standard library only.
"""

import argparse
import os
import select
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time

UCRED = struct.Struct("iII")  # struct ucred: pid, uid, gid


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--watchdog-usec", type=int, default=0, help="WATCHDOG_USEC to set; 0: no watchdog")
    parser.add_argument("--expect-ready-within", type=float, default=5.0, metavar="S")
    parser.add_argument("--min-watchdogs", type=int, default=0, metavar="K")
    parser.add_argument("--run-seconds", type=float, default=3.0, metavar="R", help="SIGTERM after R seconds")
    parser.add_argument("--stop-timeout", type=float, default=10.0, metavar="T")
    parser.add_argument("--abstract", action="store_true", help="an abstract socket name instead of a path")
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args(argv)
    if args.command[:1] == ["--"]:
        args.command = args.command[1:]
    if not args.command:
        parser.error("no command given after --")
    if args.watchdog_usec < 0 or args.min_watchdogs < 0 or args.run_seconds <= 0:
        parser.error("--watchdog-usec and --min-watchdogs must be >= 0, --run-seconds > 0")
    return args


def bind_socket(abstract, folder):
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    # Sender credentials on every datagram, as systemd asks for, to tell the main PID from others.
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_PASSCRED, 1)
    if abstract:
        name = "armap-fake-notify-%d-%d" % (os.getpid(), time.monotonic_ns())
        sock.bind("\0" + name)
        return sock, "@" + name
    path = os.path.join(folder, "notify")
    sock.bind(path)
    return sock, path


def receive_all(sock, start, messages):
    """Reads every datagram waiting on sock into messages as (seconds since start, pid, lines)."""
    while True:
        try:
            data, ancillary, _, _ = sock.recvmsg(4096, socket.CMSG_SPACE(UCRED.size), socket.MSG_DONTWAIT)
        except BlockingIOError:
            return
        pid = None
        for level, kind, payload in ancillary:
            if level == socket.SOL_SOCKET and kind == socket.SCM_CREDENTIALS:
                pid = UCRED.unpack(payload[: UCRED.size])[0]
        lines = data.decode("utf-8", "replace").split("\n")
        messages.append((time.monotonic() - start, pid, [line for line in lines if line]))


def run(args, sock, address):
    env = dict(os.environ, NOTIFY_SOCKET=address)
    if args.watchdog_usec > 0:
        env["WATCHDOG_USEC"] = str(args.watchdog_usec)
    # systemd sets WATCHDOG_PID to the main PID; the shell's $$ becomes CMD's PID after exec.
    command = ["/bin/sh", "-c", 'WATCHDOG_PID=$$ exec "$@"', "sh"] + args.command
    start = time.monotonic()
    # Its own process group stands in for the unit's control group: whatever CMD leaves behind is
    # killed with it, as KillMode=control-group does.
    child = subprocess.Popen(command, env=env, start_new_session=True)
    messages = []
    sigterm_at = None
    killed = False
    try:
        while child.poll() is None:
            now = time.monotonic() - start
            if sigterm_at is None and now >= args.run_seconds:
                child.send_signal(signal.SIGTERM)  # the main process, as systemd's stop does first
                sigterm_at = time.monotonic() - start
            elif sigterm_at is not None and now >= sigterm_at + args.stop_timeout:
                killed = True
                break
            select.select([sock], [], [], 0.02)
            receive_all(sock, start, messages)
    finally:
        try:
            os.killpg(child.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        child.wait()
    receive_all(sock, start, messages)
    return child.pid, child.returncode, sigterm_at, killed, messages


def check(args, pid, status, sigterm_at, killed, messages):
    """Returns (passed, line) per check."""

    def first(assignment, after=0.0):
        return next((t for t, _, lines in messages if assignment in lines and t >= after), None)

    results = []
    ready = first("READY=1")
    results.append((ready is not None and ready <= args.expect_ready_within,
                    "READY=1 within %.1f s (%s)" % (args.expect_ready_within,
                                                     "at %.3f s" % ready if ready is not None else "never")))
    watchdogs = [t for t, _, lines in messages if "WATCHDOG=1" in lines and (sigterm_at is None or t < sigterm_at)]
    early = [t for t in watchdogs if ready is None or t < ready]
    results.append((not early, "no WATCHDOG=1 before READY=1 (%d before)" % len(early)))
    results.append((len(watchdogs) >= args.min_watchdogs,
                    "at least %d WATCHDOG=1 before SIGTERM (%d)" % (args.min_watchdogs, len(watchdogs))))
    if args.watchdog_usec > 0 and ready is not None and sigterm_at is not None:
        beats = [ready] + [t for t in watchdogs if t >= ready] + [sigterm_at]
        gap = max(b - a for a, b in zip(beats, beats[1:]))
        limit = args.watchdog_usec / 1e6
        results.append((gap <= limit, "longest gap between keep-alives %.3f s <= WATCHDOG_USEC %.3f s" % (gap, limit)))
    strangers = sorted({sender for _, sender, _ in messages if sender != pid})
    results.append((not strangers, "every message from the main PID %d (others: %s)" % (pid, strangers or "none")))
    stopping = first("STOPPING=1", after=sigterm_at) if sigterm_at is not None else None
    results.append((stopping is not None,
                    "STOPPING=1 after SIGTERM (%s)" % ("at %.3f s" % stopping if stopping is not None else "never")))
    results.append((status == 0 and not killed, "exit status 0 (%s)" % (
        "killed after --stop-timeout" if killed else "signal %d" % -status if status < 0 else "status %d" % status)))
    return results


def main(argv):
    args = parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="armap-fake-notify-") as folder:
        sock, address = bind_socket(args.abstract, folder)
        with sock:
            pid, status, sigterm_at, killed, messages = run(args, sock, address)
    print("fake_notify_manager: NOTIFY_SOCKET=%s WATCHDOG_USEC=%d, main PID %d" % (address, args.watchdog_usec, pid))
    timeline = [(t, "pid %s  %s" % (sender, " ".join(lines))) for t, sender, lines in messages]
    if sigterm_at is not None:
        timeline.append((sigterm_at, "SIGTERM sent"))
    for t, event in sorted(timeline, key=lambda entry: entry[0]):
        print("  %8.3f s  %s" % (t, event))
    results = check(args, pid, status, sigterm_at, killed, messages)
    for passed, line in results:
        print("%s: %s" % ("ok" if passed else "FAILED", line))
    failed = sum(1 for passed, _ in results if not passed)
    print("fake_notify_manager: %s" % ("all %d checks passed" % len(results) if not failed else "%d of %d checks failed" % (failed, len(results))))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
