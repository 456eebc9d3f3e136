#!/usr/bin/env python3
"""Field faults injected into a running armapd through the HIL replay (issue 12), one kind per run:

    fault_injection_test.py KIND

armap-replay plays a simulated office bundle into armapd (--with-daemon) with `--fault KIND@...`,
while armap-pad watches the daemon's state over DDS (`watch --jsonl`, a separate process). The pass
rule for every kind:
  - the daemon keeps running and exits 0 on SIGTERM (armap-replay's verdict);
  - the pad's state shows the fault's flag, with its reason, within 1 s of the moment the fault
    becomes detectable (at once for damaged/lost/duplicated data; after the flag's own silence
    threshold for a device that goes quiet: lidar 1 s, IMU 0.5 s, PPS 1.5 s / 2.5 s), and the flag
    did not hold in the second before the fault began;
  - the flag clears after the fault ends (counter flags 2 s after the last bad item, plus 1 s);
  - every byte that reached the host is in the recording: armap-replay's check against what it
    actually sent (its sent log), datagram by datagram, IMU write by write, CAN frame by frame.
The figures (when the pad showed it, with what reason, when it cleared, the check's counts) are
printed and written to $ARMAP_FAULT_REPORT_DIR/KIND.json when that is set (docs/faults.md).
Run inside a private network namespace (tests/daemon/run_in_netns.sh)."""
import json
import os
import subprocess
import sys
import time

from hil_common import add_rig_addresses, check, cleanup, derive_rig, run, scratch, simulate, tool

# kind -> (fault arguments after the time, the flag the pad must show, seconds after the fault
# begins within which it must show (detection threshold + 1 s), seconds after the fault ends within
# which it must be gone, whether the fault needs captures pressed)
LIDAR = "lidar_h"
CASES = {
    "lidar_loss": (f"for=2,lidar={LIDAR}", "LIDAR_PACKETS", 1.0, 3.0, False),
    "lidar_reorder": ("for=2", "LIDAR_PACKETS", 1.0, 3.0, False),
    "lidar_duplicate": ("for=2", "LIDAR_PACKETS", 1.0, 3.0, False),
    "lidar_corrupt_magic": ("for=2,how=magic", "LIDAR_PACKETS", 1.0, 3.0, False),
    "lidar_corrupt_tail": ("for=2,how=tail", "LIDAR_PACKETS", 1.0, 3.0, False),
    "lidar_corrupt_random": ("for=2,how=random", "LIDAR_PACKETS", 1.0, 3.0, False),
    "lidar_foreign": ("for=2,rate=50", "LIDAR_PACKETS", 1.0, 3.0, False),
    "lidar_silent": (f"for=10,lidar={LIDAR}", "LIDAR_SILENT", 2.0, 1.5, False),
    "lidar_clock_step": ("for=3,step=1", "LIDAR_UNSYNCED", 1.0, 1.5, False),
    "lidar_unsynced": ("for=3", "LIDAR_UNSYNCED", 1.0, 1.5, False),
    "imu_garbage": ("bytes=200", "IMU_LINE_ERRORS", 1.0, 3.0, False),
    "imu_bad_checksum": ("count=3", "IMU_LINE_ERRORS", 1.0, 3.0, False),
    "imu_unplug": ("for=2", "IMU_GONE", 1.0, 8.0, False),
    "imu_mute": ("for=2", "IMU_GONE", 1.5, 8.0, False),
    "imu_reboot": ("", "IMU_LINE_ERRORS", 1.5, 4.0, False),
    # A lost PPS is overdue 1.5 s after the previous one (shown then) and counted when the next one
    # comes a second later: the flag holds 2 s after that.
    "pps_loss": ("count=1", "TIME_FRAMES_LOST", 1.5, 3.5, False),
    "pulse_loss": ("count=10", "TIME_FRAMES_LOST", 1.0, 3.0, False),
    "pps_stop": ("for=5", "TIME_SERVER_SILENT", 3.5, 1.5, False),
    "can_gone": ("for=4", "TIME_SERVER_SILENT", 3.5, 2.5, False),
    "lens_fail": ("lens=2", "CAPTURE_FAILED", 1.0, 12.0, True),
    "capture_timeout": ("", "CAPTURE_FAILED", 4.0, 14.0, True),
    "no_fired": ("", "CAPTURE_FAILED", 4.0, 14.0, True),
}
FAULT_AT_S = 5.0
# A flag that holds for a reason of its own in the first seconds (sensors appearing) is not blamed
# on the fault: only the second before the fault is looked at.
QUIET_BEFORE_S = 1.0


def kind_of(case):
    return case.rsplit("_", 1)[0] if case.startswith("lidar_corrupt_") else case


def flags_of(state):
    return {g["flag"]: g["reason"] for g in state.get("guidance", [])}


def main():
    case = sys.argv[1]
    check(case in CASES, f"{case} is a fault case ({', '.join(CASES)})")
    args, flag, show_within_s, clear_within_s, needs_captures = CASES[case]
    # The fault at 5 s, its flag gone a few seconds after it ends; a capture's failure is shown 10 s.
    duration = 22 if case == "lidar_silent" else 13 if needs_captures else 12
    work = scratch("hil-fault-" + case)
    watcher = None
    try:
        # Without the simulator's own line noise and CAN loss: the pad must show the injected fault,
        # and only it (those are every bundle's, shown the same way; the daemon tests cover them).
        bundle = simulate(os.path.join(work, "office"), seed=31, duration_s=duration,
                          extra=["--imu-corrupt-messages", "0", "--can-loss", "0"])
        add_rig_addresses(derive_rig(bundle, work))
        at = FAULT_AT_S
        if needs_captures:
            # The camera faults take the first trigger at or after their time: just before the
            # bundle's first capture request, which --press-captures replays.
            with open(os.path.join(bundle, "camera", "captures.jsonl")) as f:
                check(any(line.strip() for line in f), "the simulated bundle has captures to press")
            at = 0.0
        spec = f"{kind_of(case)}@{at}" + (f":{args}" if args else "")
        watch_out = open(os.path.join(work, "pad.jsonl"), "w")
        watcher = subprocess.Popen([tool("armap-pad"), "watch", "--jsonl"], stdout=watch_out, stderr=subprocess.DEVNULL)
        rec = os.path.join(work, "rec")
        cmd = [tool("armap-replay"), bundle, "--with-daemon", "--record", rec, "--quiet", "--json",
               "--daemon", tool("armapd"), "--fault", spec, "--settle", "3"]
        if needs_captures:
            cmd += ["--press-captures", "--press-timeout", "6"]
        p = run(cmd, check=False, timeout=300)
        time.sleep(0.5)
        watcher.terminate()
        watcher.wait(timeout=10)
        watch_out.close()
        try:
            report = json.loads(p.stdout)
        except json.JSONDecodeError:
            print(p.stdout)
            print(p.stderr, file=sys.stderr)
            raise SystemExit("FAILED: armap-replay printed no JSON")
        print(p.stderr[-3000:], file=sys.stderr)
        daemon = report.get("daemon", {})
        check(not daemon.get("failure"), f"armapd kept running and exited cleanly ({daemon.get('exit_description')})")
        fault = report["faults"][0]
        print("fault:", json.dumps(fault))
        check(fault["began"] and fault["ended"], f"the fault {spec} happened ({fault['effect']})")
        streams = report["recording"]["streams"]
        for s in streams:
            print(f"  recording {s['stream']}: {s['found']} of {s['sent']} {s['unit']}, missing {s['missing']}, "
                  f"extra {s['extra']} {s.get('note', '')}")
        check(report["recording"]["ok"], "every byte that reached the host is in the recording (sent log vs bundle)")

        states = []
        with open(os.path.join(work, "pad.jsonl")) as f:
            for line in f:
                j = json.loads(line)
                if "guidance" in j:
                    states.append(j)
        check(len(states) > 20, f"the pad received the daemon's states ({len(states)})")
        began = fault["began_host_ns"]
        ended = fault["ended_host_ns"]
        before = [s for s in states if began - QUIET_BEFORE_S * 1e9 <= s["received_host_ns"] < began]
        for s in before:
            if flag in flags_of(s):
                print(f"  before the fault ({(s['received_host_ns'] - began) * 1e-9:.2f} s): {flag}: {flags_of(s)[flag]}")
        check(before and all(flag not in flags_of(s) for s in before),
              f"{flag} did not hold in the {QUIET_BEFORE_S:.0f} s before the fault")
        shown = next((s for s in states if s["received_host_ns"] >= began and flag in flags_of(s)), None)
        check(shown is not None, f"the pad showed {flag}")
        shown_after = (shown["received_host_ns"] - began) * 1e-9
        reason = flags_of(shown)[flag]
        print(f"  pad: {flag} {shown_after:.2f} s after the fault began: \"{reason}\"")
        check(shown_after <= show_within_s, f"{flag} shown within {show_within_s:.1f} s ({shown_after:.2f} s)")
        check(len(reason) > 10, "with its reason")
        after_end = [s for s in states if s["received_host_ns"] >= max(ended, shown["received_host_ns"])]
        cleared = next((s for s in after_end if flag not in flags_of(s)), None)
        check(cleared is not None, f"{flag} cleared after the fault ended")
        cleared_after = (cleared["received_host_ns"] - ended) * 1e-9
        print(f"  pad: {flag} cleared {cleared_after:.2f} s after the fault ended")
        check(cleared_after <= clear_within_s, f"{flag} cleared within {clear_within_s:.1f} s of the end ({cleared_after:.2f} s)")
        lost = sum(s["missing"] for s in streams)
        result = {"case": case, "spec": spec, "flag": flag, "reason": reason, "shown_after_s": round(shown_after, 3),
                  "cleared_after_end_s": round(cleared_after, 3), "effect": fault["effect"],
                  "records_lost": lost, "recording": {s["stream"]: [s["found"], s["sent"], s["unit"]] for s in streams}}
        out_dir = os.environ.get("ARMAP_FAULT_REPORT_DIR")
        if out_dir:
            os.makedirs(out_dir, exist_ok=True)
            with open(os.path.join(out_dir, case + ".json"), "w") as f:
                json.dump(result, f, indent=1)
        print("result:", json.dumps(result))
    finally:
        if watcher and watcher.poll() is None:
            watcher.kill()
        cleanup(work)


if __name__ == "__main__":
    main()
