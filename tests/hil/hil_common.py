"""What the HIL tests share: the build's tools, a scratch folder, simulated bundles, runs."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

BIN = os.path.join(os.environ.get("ARMAP_BINARY_DIR", "build"), "tools")


def tool(name):
    # ARMAP_DAEMON names another armapd (scripts/sanitizers.sh: the TSan build's, with the other
    # tools from the build under test), so one instrumented daemon runs the same cases.
    other = os.environ.get("ARMAP_DAEMON") if name == "armapd" else None
    path = other or os.path.join(BIN, name)
    if not os.path.exists(path):
        sys.exit(f"{name} not built: {path}")
    return path


def run(args, timeout=600, check=True, **kw):
    """Runs a command, echoing it; returns the CompletedProcess (text)."""
    print("+", " ".join(args), flush=True)
    p = subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)
    if check and p.returncode != 0:
        print(p.stdout)
        print(p.stderr, file=sys.stderr)
        raise SystemExit(f"exit {p.returncode}: {' '.join(args)}")
    return p


def scratch(prefix):
    return tempfile.mkdtemp(prefix=prefix + "-")


def simulate(out, seed, duration_s, scene="office", extra=()):
    run([tool("armap-sim"), "--scene", scene, "--seed", str(seed), "--duration", str(duration_s),
         "--out", out, "--no-map", "--quiet", *extra])
    return out


def ate_m(reference_tum, estimate_tum):
    out = estimate_tum + ".eval.json"
    run([tool("armap-eval"), "--ref", reference_tum, "--est", estimate_tum, "--json", out])
    with open(out) as f:
        return json.load(f)["ate"]["translation_m"]["rmse"]


def check(condition, message):
    if not condition:
        raise SystemExit("FAILED: " + message)
    print("ok:", message, flush=True)


def cleanup(path):
    if os.environ.get("ARMAP_KEEP_SCRATCH"):
        print("kept", path)
    else:
        shutil.rmtree(path, ignore_errors=True)


def derive_rig(bundle, work, name="rig.yaml", **changes):
    """The bundle's rig with what a desk run needs (derive_rig_from_text). Returns the file's path."""
    with open(os.path.join(bundle, "manifest.json")) as f:
        return derive_rig_from_text(json.load(f)["rig_yaml"], work, name, **changes)


def derive_rig_from_text(rig_yaml, work, name="rig.yaml", **changes):
    """A rig file's text with what a desk run needs: the IMU at a pty path in `work`, the time server
    on UNIX datagram sockets unique to this run, the camera from a staging folder, bundles under
    work/scans. `changes` override dotted keys ("imu.device": "/x"). Returns the file's path."""
    import yaml
    rig = yaml.safe_load(rig_yaml)
    tag = f"{os.getpid()}-{os.path.basename(work)}"
    rig["imu"]["device"] = os.path.join(work, "armap-imu")
    rig["time_server"]["transport"] = "unix"
    rig["time_server"]["unix_address"] = f"@armap-can-{tag}"
    rig["time_server"]["unix_peer_address"] = f"@armap-ts-{tag}"
    rig["camera"]["backend"] = "directory"
    rig["camera"]["directory"] = os.path.join(work, "stage")
    rig["daemon"]["bundle_root"] = os.path.join(work, "scans")
    os.makedirs(rig["camera"]["directory"], exist_ok=True)
    os.makedirs(rig["daemon"]["bundle_root"], exist_ok=True)
    for key, value in changes.items():
        node = rig
        parts = key.split(".")
        for p in parts[:-1]:
            node = node[int(p)] if isinstance(node, list) else node[p]
        node[parts[-1]] = value
    path = os.path.join(work, name)
    with open(path, "w") as f:
        yaml.safe_dump(rig, f, sort_keys=False)
    return path


def add_rig_addresses(rig_path):
    """Puts the rig's lidar and host addresses on this namespace's loopback (run_in_netns.sh made it)."""
    import yaml
    with open(rig_path) as f:
        rig = yaml.safe_load(f)
    have = run(["ip", "-br", "addr", "show", "lo"]).stdout
    for lidar in rig["lidars"]:
        for ip in (lidar["lidar_ip"], lidar["host_ip"]):
            if ip + "/" not in have and not ip.startswith("127."):
                run(["ip", "addr", "add", ip + "/32", "dev", "lo"])
                have += ip + "/"


def wait_for(predicate, timeout_s, what):
    import time
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.05)
    raise SystemExit("FAILED: timed out waiting for " + what)


def thread_id(pid, name):
    """The id of the thread of process `pid` named `name` (pthread_setname_np), or None."""
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            with open(f"/proc/{pid}/task/{tid}/comm") as f:
                if f.read().strip() == name:
                    return int(tid)
        except FileNotFoundError:  # the thread ended while we looked
            pass
    return None


def manifest(bundle):
    with open(os.path.join(bundle, "manifest.json")) as f:
        return json.load(f)


class SlowDisk:
    """A real disk that can be made slow: an ext4 image on a loop device mounted at `path` (in the
    mount namespace the test runs in: ctest's `unshare -m`), and a cgroup v1 blkio write throttle on
    that device for the processes put in it (`preexec_fn=disk.enter`). `available()` is False (with
    `why`) where the kernel has no loop devices or no blkio throttle; the test then exits 77."""

    BLKIO = "/sys/fs/cgroup/blkio"

    def __init__(self, work, size_mb=400):
        self.work, self.size_mb = work, size_mb
        self.path = os.path.join(work, "slow")
        self.loop = None
        self.cgroup = os.path.join(self.BLKIO, f"armap-slow-{os.getpid()}")
        self.why = ""

    def available(self):
        if not os.path.exists(os.path.join(self.BLKIO, "blkio.throttle.write_bps_device")):
            self.why = f"no cgroup v1 blkio write throttle at {self.BLKIO}: a slow disk cannot be made here"
            return False
        image = os.path.join(self.work, "slow.img")
        with open(image, "wb") as f:
            f.truncate(self.size_mb << 20)
        run(["mkfs.ext4", "-q", image])
        p = run(["losetup", "-f", "--show", image], check=False)
        if p.returncode != 0:
            self.why = f"no loop device ({p.stderr.strip()}): a slow disk cannot be made here"
            return False
        self.loop = p.stdout.strip()
        os.makedirs(self.path)
        run(["mount", self.loop, self.path])
        rdev = os.stat(self.loop).st_rdev
        self.device = f"{os.major(rdev)}:{os.minor(rdev)}"
        os.makedirs(self.cgroup)
        return True

    def throttle(self, bytes_per_s):
        """Writes to the disk from the cgroup at most this fast; 0: unthrottled."""
        with open(os.path.join(self.cgroup, "blkio.throttle.write_bps_device"), "w") as f:
            f.write(f"{self.device} {bytes_per_s}\n")

    def enter(self):
        """preexec_fn: the child joins the throttled cgroup."""
        with open(os.path.join(self.cgroup, "cgroup.procs"), "w") as f:
            f.write(str(os.getpid()))

    def remove(self):
        subprocess.run(["umount", self.path], capture_output=True)
        if self.loop:
            subprocess.run(["losetup", "-d", self.loop], capture_output=True)
        if os.path.isdir(self.cgroup):
            os.rmdir(self.cgroup)
