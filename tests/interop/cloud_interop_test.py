#!/usr/bin/env python3
"""Every kind of point cloud armap writes, opened with the tools people open them with (Debian's
pcl-tools and python3-open3d), every field of every point compared with what the file's bytes say
(cloud_files.py reads them independently of armap's C++ readers).

The clouds come from the real tools on a small simulated bundle: armap-decode's rotations (PCD and
PLY), armap-odom's de-skewed scans (PCD) and map.ply, armap-sim's ground-truth map.ply and
armap-eval sharpness --ply. docs/file-formats.md states the conventions checked here.

usage: cloud_interop_test.py pcl|open3d TOOLS_DIR
Exit status 0 when every check passed, 1 on the first failure, 77 (ctest's skip) only when the
tool under test is not installed.
"""
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cloud_files import read_cloud  # noqa: E402

SKIP = 77
PCL_TOOLS = ["pcl_convert_pcd_ascii_binary", "pcl_voxel_grid", "pcl_pcd2ply", "pcl_ply2pcd"]

# Our field names in each format, and the Open3D tensor attribute (and column) each one becomes.
O3D_NAMES = {"x": ("positions", 0), "y": ("positions", 1), "z": ("positions", 2),
             "normal_x": ("normals", 0), "normal_y": ("normals", 1), "normal_z": ("normals", 2),
             "nx": ("normals", 0), "ny": ("normals", 1), "nz": ("normals", 2),
             "intensity": ("intensity", 0), "ring": ("ring", 0), "t": ("t", 0)}

checks = 0


def fail(what):
    print("FAIL: " + what, flush=True)
    sys.exit(1)


def check(ok, what):
    global checks
    checks += 1
    if not ok:
        fail(what)


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        fail("%s exited with %d:\n%s" % (" ".join(cmd), r.returncode, r.stdout[-3000:]))
    return r.stdout


def make_clouds(tools, work):
    """Runs armap's tools on a 3 s office bundle; returns {description: path}."""
    bundle, dec, odom = (os.path.join(work, d) for d in ("bundle", "decode", "odom"))
    run([os.path.join(tools, "armap-sim"), "--scene", "office", "--seed", "5", "--duration", "3",
         "--map-spacing", "0.25", "--out", bundle, "--quiet"])
    run([os.path.join(tools, "armap-decode"), bundle, "--lidar", "lidar_t", "-o", dec, "--quiet"])
    run([os.path.join(tools, "armap-odom"), bundle, "-o", odom, "--quiet"])
    sharp = os.path.join(work, "sharpness_map.ply")
    run([os.path.join(tools, "armap-eval"), "sharpness", odom, "--ply", sharp, "--json",
         os.path.join(work, "sharpness.json")])
    return {
        "armap-decode rotation (PCD)": os.path.join(dec, "lidar_t_000010.pcd"),
        "armap-decode rotation (PLY)": os.path.join(dec, "lidar_t_000010.ply"),
        "armap-odom de-skewed scan (PCD)": os.path.join(odom, "scans", "000012.pcd"),
        "armap-odom map (PLY)": os.path.join(odom, "map.ply"),
        "armap-sim ground-truth map (PLY)": os.path.join(bundle, "ground_truth", "map.ply"),
        "armap-eval sharpness map (PLY)": sharp,
    }


def check_conventions(name, c):
    """docs/file-formats.md: float32 x y z / normals / intensity / t, uint16 ring, t relative to
    the header's stamp."""
    check(len(c) > 100, "%s: only %d points" % (name, len(c)))
    for field, spelling in c.types.items():
        want = ("U2", "uint16") if field == "ring" else ("F4", "float")
        check(spelling in want, "%s: field %s stored as %s, expected %s" % (name, field, spelling, " or ".join(want)))
    if "t" in c.fields:
        stamp = c.stamp_tst_us()
        check(stamp is not None and stamp > 1_700_000_000_000_000,
              "%s: t present but no 'armap stamp_tst_us' comment with a TST stamp: %s" % (name, c.comments))
        t = c.fields["t"]
        check(np.all(np.abs(t) < 100.0), "%s: t not relative to the stamp (range %g..%g)" % (name, t.min(), t.max()))
        check(len(np.unique(t)) > 1 or name.endswith("map (PLY)"), "%s: every point has the same t" % name)


def same(a, b):
    """Bit-for-bit equality of two float arrays (NaN == NaN), or exact equality of integers."""
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind == "f":
        return a.shape == b.shape and np.array_equal(a.astype(np.float64), b.astype(np.float64), equal_nan=True)
    return np.array_equal(a, b)


# PLY's normal names and PCD's (PCL renames them when it converts).
ALIASES = {"nx": "normal_x", "ny": "normal_y", "nz": "normal_z",
           "normal_x": "nx", "normal_y": "ny", "normal_z": "nz"}


def compare_fields(name, ours, theirs, how, exact=True):
    for field, want in ours.fields.items():
        if field not in theirs.fields and ALIASES.get(field) in theirs.fields:
            field_there = ALIASES[field]
        else:
            field_there = field
        check(field_there in theirs.fields, "%s via %s: field %s is missing (has %s)" % (
            name, how, field, list(theirs.fields)))
        got = theirs.fields[field_there]
        check(len(got) == len(want), "%s via %s: %d points, we wrote %d" % (name, how, len(got), len(want)))
        if exact:
            bad = ~np.isclose(got.astype(np.float64), want.astype(np.float64), rtol=0, atol=0, equal_nan=True)
        else:
            # PCL's ascii output prints 7 significant digits: within 5e-7 relative of what we wrote
            bad = ~np.isclose(got.astype(np.float64), want.astype(np.float64), rtol=1e-6, atol=1e-30, equal_nan=True)
        if bad.any():
            i = int(np.argmax(bad))
            fail("%s via %s: field %s of point %d is %r, we wrote %r (%d points differ)" % (
                name, how, field, i, got[i], want[i], int(bad.sum())))
        check(True, "")


def pcl_voxel_reference(c, leaf):
    """PCL's VoxelGrid on a PCLPointCloud2 (what pcl_voxel_grid runs): voxel index from
    floor(p / leaf) - floor(min / leaf), voxels in index order, every field averaged in float32."""
    xyz = np.stack([c.fields["x"], c.fields["y"], c.fields["z"]], axis=1).astype(np.float32)
    keep = np.all(np.isfinite(xyz), axis=1)
    inv = np.float32(1.0 / leaf)
    cell = np.floor(xyz[keep] * inv).astype(np.int64)
    lo = np.floor(xyz[keep].min(axis=0) * inv).astype(np.int64)
    hi = np.floor(xyz[keep].max(axis=0) * inv).astype(np.int64)
    div = hi - lo + 1
    idx = (cell[:, 0] - lo[0]) + (cell[:, 1] - lo[1]) * div[0] + (cell[:, 2] - lo[2]) * div[0] * div[1]
    order = np.argsort(idx, kind="stable")
    uniq, start, count = np.unique(idx[order], return_index=True, return_counts=True)
    means = {}
    for field, v in c.fields.items():
        s = np.add.reduceat(v[keep][order].astype(np.float64), start)
        means[field] = s / count
    return uniq, count, means


def check_pcl(name, path, ours, work):
    base = os.path.join(work, "pcl_" + os.path.basename(path))
    if path.endswith(".pcd"):
        for mode, how in ((1, "binary"), (0, "ascii"), (2, "binary_compressed")):
            out = "%s.%s.pcd" % (base, how)
            run(["pcl_convert_pcd_ascii_binary", path, out, str(mode)])
            if mode == 2:  # back to binary with PCL itself, then compared exactly
                back = out + ".binary.pcd"
                run(["pcl_convert_pcd_ascii_binary", out, back, "1"])
                out = back
            compare_fields(name, ours, read_cloud(out), "pcl_convert_pcd_ascii_binary " + how, exact=mode != 0)
        ply = base + ".ply"
        run(["pcl_pcd2ply", "-format", "1", path, ply])
        compare_fields(name, ours, read_cloud(ply), "pcl_pcd2ply")
        # pcl_voxel_grid crashed (double free) on the 8-byte t we wrote last before; it averages
        # every field of a voxel in float32, which we recompute here.
        leaf = 0.25
        vg = base + ".voxel.pcd"
        run(["pcl_voxel_grid", path, vg, "-leaf", "%g,%g,%g" % (leaf, leaf, leaf)])
        run(["pcl_convert_pcd_ascii_binary", vg, vg + ".binary.pcd", "1"])
        got = read_cloud(vg + ".binary.pcd")
        uniq, count, means = pcl_voxel_reference(ours, leaf)
        check(len(got) == len(uniq), "%s via pcl_voxel_grid: %d voxels, expected %d" % (name, len(got), len(uniq)))
        for field, want in means.items():
            check(field in got.fields, "%s via pcl_voxel_grid: field %s missing" % (name, field))
            g = got.fields[field].astype(np.float64)
            if field == "ring":  # an integer averaged: PCL keeps it within one of the mean
                err = np.abs(g - want)
                tol = 1.0
            else:
                err = np.abs(g - want)
                tol = 1e-6 * np.maximum(np.abs(want), 1.0) * np.maximum(count, 1)
            if np.any(err > tol):
                i = int(np.argmax(err > tol))
                fail("%s via pcl_voxel_grid: field %s of voxel %d (%d points) is %r, mean %r" % (
                    name, field, i, count[i], g[i], want[i]))
    else:
        pcd = base + ".pcd"
        run(["pcl_ply2pcd", "-format", "1", path, pcd])
        compare_fields(name, ours, read_cloud(pcd), "pcl_ply2pcd")


def check_open3d(name, path, ours):
    import open3d as o3d
    t = o3d.t.io.read_point_cloud(path)
    attrs = {k: v.numpy() for k, v in t.point.items()}
    for field, want in ours.fields.items():
        attr, col = O3D_NAMES[field]
        check(attr in attrs, "%s via o3d.t.io.read_point_cloud: %s (our %s) missing, has %s" % (
            name, attr, field, sorted(attrs)))
        got = attrs[attr][:, col]
        if field == "ring":
            check(attrs[attr].dtype == np.uint16, "%s via Open3D: ring is %s" % (name, attrs[attr].dtype))
        check(same(got, want), "%s via o3d.t.io.read_point_cloud: %s differs (first %r vs %r)" % (
            name, field, got[:3], want[:3]))
    # The legacy reader keeps only positions, normals and colours: check what it keeps.
    legacy = o3d.io.read_point_cloud(path)
    pts = np.asarray(legacy.points)
    check(pts.shape == (len(ours), 3), "%s via o3d.io.read_point_cloud: %s points" % (name, pts.shape))
    for i, f in enumerate("xyz"):
        check(same(pts[:, i], ours.fields[f]), "%s via o3d.io.read_point_cloud: %s differs" % (name, f))
    if "nx" in ours.fields or "normal_x" in ours.fields:
        n = np.asarray(legacy.normals)
        nx = ours.fields.get("nx", ours.fields.get("normal_x"))
        check(n.shape[0] == len(ours) and same(n[:, 0], nx), "%s via o3d.io.read_point_cloud: normals" % name)


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("pcl", "open3d"):
        print(__doc__)
        return 2
    tool, tools_dir = sys.argv[1], sys.argv[2]
    if tool == "pcl":
        missing = [t for t in PCL_TOOLS if shutil.which(t) is None]
        if missing:
            print("SKIP: %s not installed (Debian package pcl-tools)" % " ".join(missing))
            return SKIP
    else:
        try:
            import open3d  # noqa: F401
        except ImportError as e:
            print("SKIP: open3d not importable by %s (Debian package python3-open3d): %s" % (sys.executable, e))
            return SKIP
    with tempfile.TemporaryDirectory(prefix="armap-interop-") as work:
        clouds = make_clouds(tools_dir, work)
        for name, path in clouds.items():
            ours = read_cloud(path)
            check_conventions(name, ours)
            if tool == "pcl":
                check_pcl(name, path, ours, work)
            else:
                check_open3d(name, path, ours)
            print("ok   %-36s %7d points, fields %s" % (name, len(ours), " ".join(ours.fields)), flush=True)
    print("%d checks passed" % checks)
    return 0


if __name__ == "__main__":
    sys.exit(main())
