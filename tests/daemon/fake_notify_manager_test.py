#!/usr/bin/env python3
"""fake_notify_manager.py on daemon_notify_demo: a well-behaved run passes every check (through a
socket path and an abstract name), and each way of breaking the protocol fails the check meant
to catch it, so the manager is known to be able to fail.

    fake_notify_manager_test.py MANAGER DEMO
"""

import shutil
import subprocess
import sys

MANAGER, DEMO = sys.argv[1], sys.argv[2]
WATCHDOG = ["--watchdog-usec", "1000000", "--expect-ready-within", "2", "--min-watchdogs", "3"]


def manage(options, command):
    result = subprocess.run([sys.executable, MANAGER] + options + ["--"] + command,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
    return result.returncode, result.stdout


failures = []


def expect(name, options, command, status, must_contain):
    code, output = manage(options, command)
    missing = [text for text in must_contain if text not in output]
    verdict = "ok" if code == status and not missing else "FAILED"
    print("%s: %s (exit %d, expected %d)" % (verdict, name, code, status))
    if verdict != "ok":
        failures.append(name)
        print("  missing: %s\n%s" % (missing, output))


expect("a well-behaved daemon passes", WATCHDOG + ["--run-seconds", "3"], [DEMO], 0,
       ["all 7 checks passed", "READY=1", "WATCHDOG=1", "STATUS=demo running", "STOPPING=1"])
expect("the same through an abstract socket", WATCHDOG + ["--run-seconds", "3", "--abstract"], [DEMO], 0,
       ["all 7 checks passed", "NOTIFY_SOCKET=@armap-fake-notify-"])
expect("a stalled stage stops the keep-alives", WATCHDOG + ["--run-seconds", "3"], [DEMO, "--stall", "decode"], 1,
       ["FAILED: longest gap between keep-alives", "FAILED: at least 3 WATCHDOG=1",
        "watchdog withheld: decode did not progress"])
expect("no READY=1", WATCHDOG + ["--run-seconds", "2"], [DEMO, "--skip-ready"], 1,
       ["FAILED: READY=1 within 2.0 s (never)", "FAILED: no WATCHDOG=1 before READY=1"])
expect("no STOPPING=1", WATCHDOG + ["--run-seconds", "2"], [DEMO, "--skip-stopping"], 1,
       ["FAILED: STOPPING=1 after SIGTERM (never)", "ok: exit status 0"])
expect("a failing exit status", ["--run-seconds", "1"], ["/bin/sh", "-c", "exit 3"], 1,
       ["FAILED: exit status 0 (status 3)"])
expect("a daemon that ignores SIGTERM is killed", ["--run-seconds", "1", "--stop-timeout", "1"],
       ["/bin/sh", "-c", "trap '' TERM; sleep 30"], 1, ["FAILED: exit status 0 (killed after --stop-timeout)"])
if shutil.which("systemd-notify"):
    # systemd-notify runs as a child of the shell, so its READY=1 comes from another PID.
    expect("a message from a helper process", ["--run-seconds", "1"],
           ["/bin/sh", "-c", "systemd-notify --ready; trap 'exit 0' TERM; while :; do sleep 0.1; done"], 1,
           ["FAILED: every message from the main PID"])
else:
    print("skipped: a message from a helper process (no systemd-notify)")
code, _ = manage(["--min-watchdogs", "-1"], [DEMO])
print("%s: a bad option is a usage error (exit %d)" % ("ok" if code == 2 else "FAILED", code))
if code != 2:
    failures.append("usage error")

print("fake_notify_manager_test: %s" % ("all passed" if not failures else "FAILED: " + ", ".join(failures)))
sys.exit(1 if failures else 0)
