#!/usr/bin/env python3
"""DDS Security (issue 12): armapd with the rig's daemon.dds_security on, and real second
participants in their own processes. The pad with its certificate reads the state and commands;
the viewer reads the state and cannot command; a participant without security, one with another
CA's certificate and one with an expired certificate get nothing and command nothing; the daemon
logs and counts the refusals Cyclone reports; armapd refuses to start with a security file missing
or expired, naming it. Run inside a private network namespace (tests/daemon/run_in_netns.sh)."""
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time

SOURCE = os.environ["ARMAP_SOURCE_DIR"]
BUILD = os.environ["ARMAP_BINARY_DIR"]
sys.path.insert(0, os.path.join(SOURCE, "tests", "hil"))
from hil_common import add_rig_addresses, check, derive_rig_from_text, run, tool  # noqa: E402

ARMAPD = tool("armapd")
PAD = tool("armap-pad")
INTRUDER = os.path.join(BUILD, "tests", "daemon", "dds_intruder")
DOMAIN = 41


def write_rig(work, security_dir, name="rig.yaml"):
    """The shipped rig for a desk run, on the loopback's DDS domain DOMAIN, security from `security_dir`."""
    with open(os.path.join(SOURCE, "firmware_config", "rig.yaml")) as f:
        text = f.read()
    path = derive_rig_from_text(text, work, name, **{"daemon.dds_domain_id": DOMAIN, "daemon.dds_interface": "lo",
                                                     "daemon.dds_security": security_dir,
                                                     "daemon.lock_memory": False})
    add_rig_addresses(path)
    return path


def pad(*args, security=None, timeout=60):
    cmd = [PAD, "--interface", "lo", "--domain", str(DOMAIN)]
    if security:
        cmd += ["--security", security]
    return run(cmd + list(args), timeout=timeout, check=False)


def intrude(security=None):
    cmd = [INTRUDER, "--interface", "lo", "--domain", str(DOMAIN), "--duration-s", "4"]
    if security:
        cmd += ["--security", security]
    r = run(cmd, timeout=120, check=False)
    print(r.stdout.strip(), r.stderr.strip()[-600:])
    return json.loads(r.stdout.strip().splitlines()[-1])


work = tempfile.mkdtemp(prefix="dds-security-")
daemon = None
try:
    certs = os.path.join(work, "certs")
    r = run([os.path.join(SOURCE, "scripts", "dds-security", "make-certs.sh"), certs, "--domain", str(DOMAIN),
             "--test-intruders"], check=False)
    check(r.returncode == 0, "make-certs.sh makes the CAs and the participants' folders: " + r.stdout.strip())
    rig = write_rig(work, os.path.join(certs, "daemon"))
    log_path = os.path.join(work, "armapd.log")
    log = open(log_path, "w")
    daemon = subprocess.Popen([ARMAPD, "--rig", rig], stdout=log, stderr=subprocess.STDOUT)

    state = pad("state", "--json", "--timeout-s", "20", security=os.path.join(certs, "pad"))
    check(state.returncode == 0 and json.loads(state.stdout)["state"]["rig_name"] == "backpack-01",
          "the pad with its certificate reads the daemon's state")
    start = pad("start", "--name", "secure", security=os.path.join(certs, "pad"))
    check(start.returncode == 0 and "start ok" in start.stdout, "the pad's command is taken: " + start.stdout.strip())
    # Commands cross the loopback encrypted: a sniffer on lo (AF_PACKET, in this namespace) sees the
    # RTPS traffic but not the name a second start carries (refused while recording, so the name
    # never reaches the state, which is signed, not encrypted).
    marker = "armap-secret-session-7c1d"
    sniffer = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
    sniffer.setsockopt(socket.SOL_SOCKET, getattr(socket, "SO_RCVBUFFORCE", 33), 64 << 20)  # Linux: 33
    sniffer.bind(("lo", 0))
    sniffer.setblocking(False)
    again = pad("start", "--name", marker, security=os.path.join(certs, "pad"))
    frames = []
    while True:
        try:
            frames.append(sniffer.recv(65536))
        except BlockingIOError:
            break
    sniffer.close()
    rtps = sum(b"RTPS" in f for f in frames)
    check(again.returncode == 1 and "refused" in again.stderr, "a second start is refused: " + again.stderr.strip())
    check(rtps > 20, f"the sniffer saw the DDS traffic of that exchange ({rtps} RTPS frames)")
    check(not any(marker.encode() in f for f in frames), "the command's content is not on the wire in clear")
    check(any(b"backpack-01" in f for f in frames),
          "while the state, signed and not encrypted, is: the sniffer does see payloads in clear")
    stop = pad("stop", security=os.path.join(certs, "pad"))
    check(stop.returncode == 0 and "stop ok" in stop.stdout, "and the next one")

    viewer = os.path.join(certs, "viewer")
    check(pad("state", "--timeout-s", "20", security=viewer).returncode == 0, "the viewer reads the state")
    refused = pad("capture", security=viewer)
    check(refused.returncode == 1 and "Not Allowed By Security" in refused.stderr,
          "the viewer cannot command: " + refused.stderr.strip())

    nothing = pad("state", "--timeout-s", "5")
    check(nothing.returncode == 1 and "no state" in nothing.stderr,
          "a pad without security sees no daemon: " + nothing.stderr.strip())
    expired = pad("state", "--timeout-s", "5", security=os.path.join(certs, "expired_pad"))
    check(expired.returncode == 1 and "expired on" in expired.stderr,
          "armap-pad says an expired certificate is expired: " + expired.stderr.strip())

    attempts = {name: intrude(None if name == "none" else os.path.join(certs, name))
                for name in ("none", "foreign_pad", "expired_pad", "viewer")}
    for name, got in attempts.items():
        readable = got["state_samples"] > 0
        check(got["result_samples"] == 0 and got["command_readers_matched"] == 0,
              f"{name}: no command of it reaches the daemon, no result reaches it")
        check(readable == (name == "viewer"), f"{name}: {'reads' if readable else 'does not read'} the state")
        check(got["pose_samples"] == 0 or name == "viewer", f"{name}: no poses")
    check(attempts["expired_pad"]["participant"].startswith("refused"),
          "an expired certificate makes no participant at all")
    check(attempts["viewer"]["command_writer"].startswith("refused") and
          "Not Allowed By Security" in attempts["viewer"]["command_writer"],
          "the viewer's permissions allow no command writer")
    # The pad still works after all that.
    check(pad("state", "--timeout-s", "10", security=os.path.join(certs, "pad")).returncode == 0,
          "the pad still reads the state")

    daemon.terminate()
    daemon.wait(timeout=30)
    log.close()
    text = open(log_path).read()
    print(text[-3000:])
    check(daemon.returncode == 0, "armapd ran through it all and exits 0")
    check("DDS Security refused participant" in text and "without DDS Security" in text,
          "the daemon logs the participant without security it refused")
    summary = [line for line in text.splitlines() if "summary: DDS Security refused" in line]
    check(len(summary) == 1 and int(summary[0].split("refused ")[1].split()[0]) >= 1,
          "and counts the refusals: " + (summary[0] if summary else "no summary line"))

    # armapd refuses to start with its security files wrong, naming the file.
    broken = os.path.join(work, "broken")
    shutil.copytree(os.path.join(certs, "daemon"), broken)
    os.remove(os.path.join(broken, "key.pem"))
    r = run([ARMAPD, "--rig", write_rig(work, broken, "rig-broken.yaml")], timeout=30, check=False)
    check(r.returncode != 0 and "daemon.dds_security" in r.stderr and "key.pem: no such file" in r.stderr,
          "a missing key: armapd does not start: " + r.stderr.strip()[-300:])
    expired_daemon = os.path.join(work, "expired-daemon")
    shutil.copytree(os.path.join(certs, "expired_pad"), expired_daemon)
    r = run([ARMAPD, "--rig", write_rig(work, expired_daemon, "rig-expired.yaml")], timeout=30, check=False)
    check(r.returncode != 0 and "expired on" in r.stderr, "an expired certificate: armapd does not start: " +
          r.stderr.strip()[-300:])
finally:
    if daemon and daemon.poll() is None:
        daemon.kill()
    if os.environ.get("ARMAP_KEEP_SCRATCH"):
        print("kept", work)
    else:
        shutil.rmtree(work, ignore_errors=True)
