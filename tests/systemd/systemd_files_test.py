#!/usr/bin/env python3
"""Checks systemd/ with systemd's own tools; PID 1 need not be systemd.

    systemd_files_test.py verify|security|tmpfiles SOURCE_DIR

verify:   `systemd-analyze verify` on a copy of armapd.service whose only change is
          ExecStart=/bin/true (armapd is not installed here). verify exits 0 on parse errors
          (research/architecture.md section 4), so ANY line it prints is a failure.
security: `systemd-analyze security --offline=yes --threshold=30`: the exposure score (printed)
          must be at most 3.0.
tmpfiles: armap.sysusers and armap.conf applied to a scratch root with systemd-sysusers and
          systemd-tmpfiles --root: the user exists and owns /srv/scans, mode 0750; and the unit's
          User=, Group= and ReadWritePaths= name that user and that folder.

Each check is first shown to fail on a deliberately broken copy, so a checker that can no longer
fail is caught. Exit 0 passed, 1 failed, 77 skipped (the tool is missing, or not root for chown).
"""

import os
import re
import shutil
import stat
import subprocess
import sys
import tempfile

SKIP = 77
failures = []


def report(passed, line):
    print("%s: %s" % ("ok" if passed else "FAILED", line))
    if not passed:
        failures.append(line)


def run(command, cwd=None):
    result = subprocess.run(command, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return result.returncode, result.stdout


def read_unit(source):
    with open(os.path.join(source, "systemd", "armapd.service"), encoding="utf-8") as f:
        return f.read()


def write_unit(folder, text):
    """The unit under its real name (verify and security read the unit's type from it)."""
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "armapd.service")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def with_true_exec(unit):
    return re.sub(r"^ExecStart=.*$", "ExecStart=/bin/true", unit, count=1, flags=re.M)


def verify_output(path):
    code, output = run(["systemd-analyze", "verify", path], cwd=os.path.dirname(path))
    lines = [line for line in output.splitlines() if line.strip()]
    return code, lines


def check_verify(source, scratch):
    real = read_unit(source)
    copy = with_true_exec(real)
    changed = [(a, b) for a, b in zip(real.splitlines(), copy.splitlines()) if a != b]
    report(len(changed) == 1 and changed[0][0].startswith("ExecStart=") and len(real.splitlines()) == len(copy.splitlines()),
           "the checked copy differs from systemd/armapd.service only in ExecStart= (%d lines differ)" % len(changed))

    for index, (name, broken, expected) in enumerate([
        ("Type=notifyy", copy.replace("Type=notify\n", "Type=notifyy\n"), "Failed to parse service type"),
        ("a misspelled key", copy.replace("ProtectSystem=strict", "ProtectSytem=strict"), "Unknown key"),
    ]):
        code, lines = verify_output(write_unit(os.path.join(scratch, "broken-%d" % index), broken))
        report(any(expected in line for line in lines),
               "verify reports a copy with %s (%s)" % (name, lines[0] if lines else "no output, exit %d" % code))

    code, lines = verify_output(write_unit(os.path.join(scratch, "unit"), copy))
    for line in lines:
        print("  verify: " + line)
    report(code == 0 and not lines, "systemd-analyze verify armapd.service: exit %d, %d lines of output" % (code, len(lines)))


def exposure(path, threshold=30):
    code, output = run(["systemd-analyze", "security", "--offline=yes", "--threshold=%d" % threshold, path],
                       cwd=os.path.dirname(path))
    match = re.search(r"Overall exposure level for armapd\.service: ([0-9.]+) (\S+)", output)
    return code, (float(match.group(1)), match.group(2)) if match else None, output


HARDENING = re.compile(r"^(Protect\w+|Private\w+|Restrict\w+|SystemCall\w+|CapabilityBoundingSet|NoNewPrivileges|"
                       r"MemoryDenyWriteExecute|LockPersonality|DevicePolicy|DeviceAllow|RemoveIPC|UMask|User|Group)=.*\n",
                       re.M)


def check_security(source, scratch):
    unit = read_unit(source)
    code, score, output = exposure(write_unit(os.path.join(scratch, "unit"), unit))
    if score is None:
        report(False, "no exposure level in the output of systemd-analyze security:\n" + output)
        return
    print("exposure score of armapd.service: %.1f %s (systemd-analyze security --offline=yes)" % score)
    report(code == 0 and score[0] <= 3.0, "exposure %.1f <= 3.0, --threshold=30 exits %d" % (score[0], code))

    _, without_protect, _ = exposure(write_unit(os.path.join(scratch, "no-protect-system"),
                                                re.sub(r"^ProtectSystem=.*\n", "", unit, flags=re.M)))
    report(without_protect is not None and without_protect[0] > score[0],
           "removing ProtectSystem= raises the score (%s)" % (without_protect[0] if without_protect else "none"))
    code, bare, _ = exposure(write_unit(os.path.join(scratch, "bare"), HARDENING.sub("", unit)))
    report(code != 0 and bare is not None and bare[0] > 3.0,
           "without its hardening the unit fails --threshold=30 (exposure %s, exit %d)" % (bare[0] if bare else "none", code))


def unit_setting(unit, key):
    match = re.search(r"^%s=(.*)$" % key, unit, flags=re.M)
    return match.group(1).strip() if match else None


def apply_to_root(root, sysusers, tmpfiles):
    os.makedirs(os.path.join(root, "etc"), exist_ok=True)
    code_users, out_users = run(["systemd-sysusers", "--root=" + root, sysusers])
    code_files, out_files = run(["systemd-tmpfiles", "--root=" + root, "--create", tmpfiles])
    return code_users, code_files, out_users + out_files


def passwd_entry(root, user):
    with open(os.path.join(root, "etc", "passwd"), encoding="utf-8") as f:
        for line in f:
            fields = line.rstrip("\n").split(":")
            if fields[0] == user:
                return int(fields[2]), int(fields[3])
    return None


def check_tmpfiles(source, scratch):
    if os.geteuid() != 0:
        print("skipped: systemd-tmpfiles needs root to give /srv/scans to armap")
        return SKIP
    folder = os.path.join(source, "systemd")
    sysusers, tmpfiles = os.path.join(folder, "armap.sysusers"), os.path.join(folder, "armap.conf")

    broken = os.path.join(scratch, "broken.conf")
    with open(broken, "w", encoding="utf-8") as f:
        f.write("d /srv/scans 0750 armapp armap -\n")
    _, code_files, _ = apply_to_root(os.path.join(scratch, "broken-root"), sysusers, broken)
    report(code_files != 0, "systemd-tmpfiles refuses an owner sysusers did not create (exit %d)" % code_files)

    root = os.path.join(scratch, "root")
    code_users, code_files, output = apply_to_root(root, sysusers, tmpfiles)
    report(code_users == 0 and code_files == 0,
           "systemd-sysusers and systemd-tmpfiles --create exit 0 (%d, %d) %s" % (code_users, code_files, output.strip()))
    ids = passwd_entry(root, "armap")
    report(ids is not None, "sysusers created the user armap (%s)" % (ids,))
    scans = os.path.join(root, "srv", "scans")
    if ids is not None and os.path.isdir(scans):
        info = os.stat(scans)
        report((info.st_uid, info.st_gid) == ids and stat.S_IMODE(info.st_mode) == 0o750,
               "/srv/scans owned by armap, mode %o" % stat.S_IMODE(info.st_mode))
    else:
        report(False, "/srv/scans was not created")

    unit = read_unit(source)
    report(unit_setting(unit, "User") == "armap" and unit_setting(unit, "Group") == "armap",
           "the unit runs as the user and group sysusers creates")
    report(unit_setting(unit, "ReadWritePaths") == "/srv/scans", "the unit may write the folder tmpfiles creates")
    return 0


def main(argv):
    if len(argv) != 2 or argv[0] not in ("verify", "security", "tmpfiles"):
        print(__doc__)
        return 2
    tool = {"verify": "systemd-analyze", "security": "systemd-analyze", "tmpfiles": "systemd-tmpfiles"}[argv[0]]
    if shutil.which(tool) is None:
        print("skipped: %s is not installed" % tool)
        return SKIP
    check = {"verify": check_verify, "security": check_security, "tmpfiles": check_tmpfiles}[argv[0]]
    with tempfile.TemporaryDirectory(prefix="armap-systemd-test-") as scratch:
        if check(argv[1], scratch) == SKIP:
            return SKIP
    print("systemd_files_test %s: %s" % (argv[0], "passed" if not failures else "%d checks FAILED" % len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
