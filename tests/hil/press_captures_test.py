#!/usr/bin/env python3
"""armap-replay plays the operator (--press-captures, issue 11's main job): at each capture request
the bundle recorded, it presses "capture" over DDS as the pad does, the daemon triggers, the replay
answers as the time server and stages the bundle's images. The recording must then hold every one of
the bundle's captures, under the same ids, at (nearly) the same TSTs, with the very bytes of its lens
images: that is what lets the AR Map of a recording be measured against the simulator's truth file by
file. Run inside a private network namespace (tests/daemon/run_in_netns.sh)."""
import json
import os

from hil_common import add_rig_addresses, check, cleanup, derive_rig, manifest, run, scratch, simulate, tool

# The press's DDS round trip and the daemon's trigger: the operator stands still at a capture (the
# simulator's operator presses a second after halting), so tens of ms cost nothing in pose.
TST_TOLERANCE_MS = 100

work = scratch("hil-press")
try:
    bundle = simulate(os.path.join(work, "office"), seed=21, duration_s=30)
    with open(os.path.join(bundle, "camera", "captures.jsonl")) as f:
        simulated = [json.loads(line) for line in f]
    check(len(simulated) >= 2 and all(c["status"] == "ok" and len(c["files"]) == 4 for c in simulated),
          f"the simulated bundle has {len(simulated)} captures with their four lens images")
    add_rig_addresses(derive_rig(bundle, work))
    rec = os.path.join(work, "rec")
    out = run([tool("armap-replay"), bundle, "--with-daemon", "--record", rec, "--quiet", "--json", "--press-captures",
               "--daemon", tool("armapd")], check=False)
    print(out.stderr)
    report = json.loads(out.stdout)
    print(json.dumps(report["presses"], indent=1))
    check(out.returncode == 0 and report["ok"], "the replay, its recording check and every press are ok")
    check(report["can"]["captures_due"] == len(simulated) and len(report["presses"]) == len(simulated),
          "one press per recorded capture request")
    check(all(p["ok"] and p["lenses_ok"] == 4 for p in report["presses"]), "every press took its four lenses")

    with open(os.path.join(rec, "camera", "captures.jsonl")) as f:
        captures = [json.loads(line) for line in f]
    check(len(captures) == len(simulated) and all(c["status"] == "ok" for c in captures),
          f"the recording holds {len(captures)} captures, all ok")
    check([c["capture_id"] for c in captures] == [c["capture_id"] for c in simulated],
          "under the bundle's capture ids")
    offsets_ms = [(r["tst_us"] - s["tst_us"]) / 1000 for r, s in zip(captures, simulated)]
    print("TST offsets (recording - bundle), ms:", ", ".join(f"{o:.2f}" for o in offsets_ms))
    check(all(abs(o) < TST_TOLERANCE_MS for o in offsets_ms),
          f"at the recorded instants (within {TST_TOLERANCE_MS} ms; worst {max(abs(o) for o in offsets_ms):.2f} ms)")

    def image_bytes(bundle_dir, rel):
        with open(os.path.join(bundle_dir, rel), "rb") as img:
            return img.read()

    for r, s in zip(captures, simulated):
        check([os.path.basename(p) for p in r["files"]] == [os.path.basename(p) for p in s["files"]] and
              all(image_bytes(rec, a) == image_bytes(bundle, b) for a, b in zip(r["files"], s["files"])),
              f"capture {r['capture_id']}: the recorded lens images are the simulator's, byte for byte")
    check(manifest(rec)["closing_state"] == "clean", "the recording is closed clean")

    # The same through a daemon with DDS Security on: the presses go with the pad's certificate.
    import yaml
    rig_text = manifest(bundle)["rig_yaml"]
    secure_rig = yaml.safe_load(rig_text)
    domain = secure_rig["daemon"]["dds_domain_id"]
    certs = os.path.join(work, "certs")
    run([os.path.join(os.environ["ARMAP_SOURCE_DIR"], "scripts", "dds-security", "make-certs.sh"), certs,
         "--domain", str(domain), "--rig", secure_rig["rig_name"]])
    secure_rig["daemon"]["dds_security"] = os.path.join(certs, "daemon")
    rig_path = os.path.join(work, "secure-rig.yaml")
    with open(rig_path, "w") as f:
        yaml.safe_dump(secure_rig, f, sort_keys=False)
    secure_rec = os.path.join(work, "secure-rec")
    out = run([tool("armap-replay"), bundle, "--rig", rig_path, "--with-daemon", "--record", secure_rec, "--quiet",
               "--json", "--press-captures", "--press-security", os.path.join(certs, "pad"), "--daemon",
               tool("armapd")], check=False)
    report = json.loads(out.stdout)
    with open(os.path.join(secure_rec, "camera", "captures.jsonl")) as f:
        secure_captures = [json.loads(line) for line in f]
    check(out.returncode == 0 and report["ok"] and len(secure_captures) == len(simulated) and
          all(c["status"] == "ok" for c in secure_captures),
          f"with DDS Security on, every press is taken too ({len(secure_captures)} captures)")
finally:
    cleanup(work)
