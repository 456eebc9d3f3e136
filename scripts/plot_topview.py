#!/usr/bin/python3
"""Top view of a point cloud coloured by height, with TUM trajectories drawn on top.

For documentation figures only (needs python3-numpy and python3-matplotlib; no test depends on it).
Reads the clouds armap's core/io writes: PLY (ascii, binary little/big endian) and PCD (ascii,
binary) with at least x, y, z; any other fields are skipped. Each map cell shows the highest
point below --zmax (so a ceiling can be cut away to see the floor plan).

  scripts/plot_topview.py --cloud out/office-seed1/ground_truth/map.ply \\
      --traj out/office-seed1/ground_truth/trajectory.tum --zmax 2.0 --out office.png
"""

import argparse
import math
import os
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar  # noqa: E402

PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}


class CloudError(Exception):
    pass


def read_header_lines(f, path, end_token):
    """Header lines up to and including the one starting with end_token; byte offset after it."""
    lines = []
    while True:
        raw = f.readline()
        if not raw:
            raise CloudError(f"{path}: header ends before '{end_token}'")
        line = raw.decode("ascii", errors="replace").strip()
        lines.append(line)
        if line.split(" ")[0] == end_token:
            return lines, f.tell()
        if len(lines) > 10000:
            raise CloudError(f"{path}: no '{end_token}' in the first 10000 header lines")


def read_ply(path):
    with open(path, "rb") as f:
        lines, data_offset = read_header_lines(f, path, "end_header")
    if not lines or lines[0] != "ply":
        raise CloudError(f"{path}:1: not a PLY file")
    fmt = None
    elements = []  # (name, count, [(prop, dtype)] or None for list properties)
    for no, line in enumerate(lines[1:], start=2):
        tok = line.split()
        if not tok or tok[0] in ("comment", "obj_info", "end_header"):
            continue
        if tok[0] == "format":
            fmt = tok[1]
        elif tok[0] == "element":
            elements.append([tok[1], int(tok[2]), []])
        elif tok[0] == "property":
            if not elements:
                raise CloudError(f"{path}:{no}: property before any element")
            if tok[1] == "list":  # faces etc.: variable size, only readable after the vertices
                elements[-1][2] = None
                continue
            if tok[1] not in PLY_TYPES:
                raise CloudError(f"{path}:{no}: unknown property type '{tok[1]}'")
            if elements[-1][2] is not None:
                elements[-1][2].append((tok[2], PLY_TYPES[tok[1]]))
        else:
            raise CloudError(f"{path}:{no}: unexpected header line '{line}'")
    vertex = [e for e in elements if e[0] == "vertex"]
    if not vertex or elements[0][0] != "vertex":
        raise CloudError(f"{path}: no vertex element first (only vertex-first files are read)")
    _, n, props = vertex[0]
    if props is None or not {"x", "y", "z"} <= {p for p, _ in props}:
        raise CloudError(f"{path}: vertex element lacks x, y, z")
    if fmt == "ascii":
        cols = [p for p, _ in props]
        data = np.loadtxt(path, skiprows=len(lines), max_rows=n, ndmin=2)
        if data.shape[0] < n:
            raise CloudError(f"{path}: {data.shape[0]} of {n} vertices present")
        return np.stack([data[:, cols.index(c)] for c in "xyz"], axis=1)
    if fmt not in ("binary_little_endian", "binary_big_endian"):
        raise CloudError(f"{path}: unsupported PLY format '{fmt}'")
    order = "<" if fmt == "binary_little_endian" else ">"
    dtype = np.dtype([(p, order + t) for p, t in props])
    available = (os.path.getsize(path) - data_offset) // dtype.itemsize
    if available < n:
        raise CloudError(f"{path}: {available} of {n} vertices present (file cut short)")
    rec = np.memmap(path, dtype=dtype, mode="r", offset=data_offset, shape=(n,))
    return rec


def read_pcd(path):
    with open(path, "rb") as f:
        lines, data_offset = read_header_lines(f, path, "DATA")
    head = {}
    for line in lines:
        tok = line.split()
        if tok and not tok[0].startswith("#"):
            head[tok[0].upper()] = tok[1:]
    try:
        fields = head["FIELDS"]
        sizes = [int(s) for s in head["SIZE"]]
        types = head["TYPE"]
        counts = [int(c) for c in head.get("COUNT", ["1"] * len(fields))]
        n = int(head["POINTS"][0]) if "POINTS" in head else int(head["WIDTH"][0]) * int(head["HEIGHT"][0])
        data_kind = head["DATA"][0]
    except (KeyError, ValueError, IndexError) as e:
        raise CloudError(f"{path}: bad PCD header ({e})") from None
    if not {"x", "y", "z"} <= set(fields):
        raise CloudError(f"{path}: FIELDS lack x, y, z")
    if data_kind == "ascii":
        offsets, col = {}, 0
        for name, count in zip(fields, counts):
            offsets[name] = col
            col += count
        data = np.loadtxt(path, skiprows=len(lines), max_rows=n, ndmin=2)
        return np.stack([data[:, offsets[c]] for c in "xyz"], axis=1)
    if data_kind != "binary":
        raise CloudError(f"{path}: DATA {data_kind} is not supported")
    parts = []
    for i, (name, size, kind, count) in enumerate(zip(fields, sizes, types, counts)):
        base = {"F": "f", "I": "i", "U": "u"}[kind] + str(size)
        parts.append((name if name != "_" else f"_pad{i}", "<" + base, (count,) if count > 1 else ()))
    dtype = np.dtype(parts)
    available = (os.path.getsize(path) - data_offset) // dtype.itemsize
    if available < n:
        raise CloudError(f"{path}: {available} of {n} points present (file cut short)")
    return np.memmap(path, dtype=dtype, mode="r", offset=data_offset, shape=(n,))


def load_xyz(path, max_points):
    """x, y, z columns (float64), at most max_points drawn at random (seeded: the same figure every run;
    a regular stride would alias with the regular sampling of simulated surfaces into moire)."""
    ext = os.path.splitext(path)[1].lower()
    if ext == ".ply":
        cloud = read_ply(path)
    elif ext == ".pcd":
        cloud = read_pcd(path)
    else:
        raise CloudError(f"{path}: expected .ply or .pcd")
    n = cloud.shape[0]
    if n > max_points:
        sub = cloud[np.sort(np.random.default_rng(0).choice(n, size=max_points, replace=False))]
    else:
        sub = cloud[:]
    if sub.dtype.names:
        xyz = np.stack([np.asarray(sub[c], dtype=np.float64) for c in "xyz"], axis=1)
    else:
        xyz = np.asarray(sub, dtype=np.float64)
    return xyz[np.all(np.isfinite(xyz), axis=1)], n


def load_tum(path):
    rows = []
    with open(path) as f:
        for no, line in enumerate(f, start=1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            tok = line.split()
            if len(tok) != 8:
                raise CloudError(f"{path}:{no}: expected 8 values 't x y z qx qy qz qw', got {len(tok)}")
            try:
                rows.append([float(v) for v in tok[1:4]])
            except ValueError:
                raise CloudError(f"{path}:{no}: not a number") from None
    if not rows:
        raise CloudError(f"{path}: no poses")
    return np.array(rows)


def height_raster(xyz, res_m, zmin, zmax):
    """Per cell the highest z in [zmin, zmax]; NaN where empty. Returns grid and extent."""
    keep = (xyz[:, 2] <= zmax) & (xyz[:, 2] >= zmin)
    pts = xyz[keep]
    if pts.shape[0] == 0:
        raise CloudError(f"no cloud points between z = {zmin} and {zmax} m")
    x0, y0 = pts[:, 0].min(), pts[:, 1].min()
    ix = ((pts[:, 0] - x0) / res_m).astype(np.int64)
    iy = ((pts[:, 1] - y0) / res_m).astype(np.int64)
    w, h = ix.max() + 1, iy.max() + 1
    grid = np.full(h * w, np.nan)
    order = np.argsort(pts[:, 2], kind="stable")  # ascending: the highest point is written last
    grid[(iy * w + ix)[order]] = pts[order, 2]
    return grid.reshape(h, w), (x0, x0 + w * res_m, y0, y0 + h * res_m)


def nice_length(span_m):
    """1, 2 or 5 times a power of ten, about a fifth of the span."""
    target = span_m / 5.0
    power = 10.0 ** math.floor(math.log10(target))
    for m in (5, 2, 1):
        if m * power <= target:
            return m * power
    return power


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cloud", help="PLY or PCD point cloud")
    ap.add_argument("--traj", action="append", default=[], help="TUM trajectory (repeatable)")
    ap.add_argument("--out", required=True, help="output PNG")
    ap.add_argument("--zmax", type=float, default=math.inf, help="drop points above this height, m")
    ap.add_argument("--zmin", type=float, default=-math.inf, help="drop points below this height, m")
    ap.add_argument("--title", default=None)
    ap.add_argument("--res", type=float, default=0.0, help="map cell size, m (default: extent / 800)")
    ap.add_argument("--max-points", type=int, default=4_000_000, help="subsample the cloud to this many")
    ap.add_argument("--dpi", type=int, default=150)
    args = ap.parse_args(argv)
    if not args.cloud and not args.traj:
        ap.error("give --cloud and/or --traj")

    xyz = None
    if args.cloud:
        xyz, total = load_xyz(args.cloud, args.max_points)
    trajs = [load_tum(path) for path in args.traj]
    # Figure shaped like the scene so a long corridor does not float in white space.
    pts = np.vstack(([xyz[:, :2]] if xyz is not None else []) + [p[:, :2] for p in trajs])
    aspect = max(np.ptp(pts[:, 1]), 1e-3) / max(np.ptp(pts[:, 0]), 1e-3)
    fig, ax = plt.subplots(figsize=(11, min(14, max(4, 9 * aspect + 1.5))))
    bounds = []
    if xyz is not None:
        span = max(np.ptp(xyz[:, 0]), np.ptp(xyz[:, 1]), 1e-3)
        res = args.res if args.res > 0 else span / 800.0
        grid, extent = height_raster(xyz, res, args.zmin, args.zmax)
        im = ax.imshow(grid, origin="lower", extent=extent, cmap="viridis", interpolation="nearest")
        fig.colorbar(im, ax=ax, shrink=0.8, label="height z [m]")
        bounds.append(extent)
        cloud_note = f"{os.path.basename(args.cloud)}: {total:,} points ({xyz.shape[0]:,} drawn, cell {res * 100:.1f} cm)"
    colours = ["#e41a1c", "#ff7f00", "#f781bf", "#ffffff", "#a65628"]
    for k, (path, p) in enumerate(zip(args.traj, trajs)):
        c = colours[k % len(colours)]
        label = os.path.join(os.path.basename(os.path.dirname(path)), os.path.basename(path))
        ax.plot(p[:, 0], p[:, 1], "-", color=c, lw=1.4, label=label)
        ax.plot(p[0, 0], p[0, 1], "o", color=c, ms=6, mec="k")
        bounds.append((p[:, 0].min(), p[:, 0].max(), p[:, 1].min(), p[:, 1].max()))
    b = np.array(bounds)
    span = max(b[:, 1].max() - b[:, 0].min(), b[:, 3].max() - b[:, 2].min(), 1e-3)
    bar = nice_length(span)
    ax.add_artist(AnchoredSizeBar(ax.transData, bar, f"{bar:g} m", "lower right", pad=0.6, color="black",
                                  frameon=True, size_vertical=span / 300.0))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_facecolor("white")
    title = args.title or (os.path.basename(args.cloud) if args.cloud else "trajectories")
    if args.cloud:
        title += "\n" + cloud_note + ("" if math.isinf(args.zmax) else f", z <= {args.zmax:g} m")
    ax.set_title(title, fontsize=10)
    if args.traj:
        ax.legend(loc="upper right", fontsize=8, framealpha=0.8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=args.dpi)
    print(f"plot_topview: wrote {args.out}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except (CloudError, OSError) as e:
        print(f"plot_topview: {e}", file=sys.stderr)
        sys.exit(1)
