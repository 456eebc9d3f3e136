#!/usr/bin/python3
"""Independent check of the KITTI seq 00 frame 0 -> 1 registration (tests/real/kitti_pair_test.cpp).

Dense point-to-plane ICP of every point of frame 1 (every third, 3-40 m) against all points of
frame 0 (normals from 10 nearest neighbours, Cauchy weights at 5 cm), from the identity and from
the ground truth, compared with KITTI's ground-truth relative pose Tr^-1 * P0^-1 * P1 * Tr.
Shares no code with armap. Needs python3-numpy and python3-scipy.

  scripts/check_kitti_pair_icp.py [../shared/data/real/kitti00_pair]
"""
import sys

import numpy as np
from scipy.spatial import cKDTree

d = (sys.argv[1] if len(sys.argv) > 1 else "../shared/data/real/kitti00_pair").rstrip("/") + "/"
a = np.fromfile(d + "000000.bin", dtype=np.float32).reshape(-1, 3).astype(float)
b = np.fromfile(d + "000001.bin", dtype=np.float32).reshape(-1, 3).astype(float)


def h(m):
    return np.vstack([m, [0, 0, 0, 1]])


P = [h(np.array(l.split(), float).reshape(3, 4)) for l in open(d + "KITTI_00_gt.txt").readlines()[:2]]
Tr = h(np.array(open(d + "calib_Tr.txt").read().split()[1:], float).reshape(3, 4))
gt = np.linalg.inv(Tr) @ np.linalg.inv(P[0]) @ P[1] @ Tr


def sel(p):
    r = np.linalg.norm(p, axis=1)
    return p[(r > 3) & (r < 40)]


a2, b2 = sel(a), sel(b)[::3]
tree = cKDTree(a2)
_, nn = tree.query(a2, k=10)
nb = a2[nn]
c = nb.mean(1)
w, v = np.linalg.eigh(np.einsum("nki,nkj->nij", nb - c[:, None], nb - c[:, None]))
normals, planar = v[:, :, 0], w[:, 0] < 0.2 * w[:, 1]

print("ground truth t =", gt[:3, 3].round(4), "m")
for name, T0 in (("identity", np.eye(4)), ("ground truth", gt)):
    T = T0.copy()
    for _ in range(40):
        q = b2 @ T[:3, :3].T + T[:3, 3]
        dist, j = tree.query(q)
        m = (dist < 0.5) & planar[j]
        n = normals[j[m]]
        r = np.einsum("ni,ni->n", q[m] - a2[j[m]], n)
        J = np.hstack([np.cross(q[m], n), n])
        wg = 1 / (1 + (r / 0.05) ** 2)
        x = np.linalg.solve((J * wg[:, None]).T @ J, -(J * wg[:, None]).T @ r)
        th = x[:3]
        ang = np.linalg.norm(th)
        K = np.array([[0, -th[2], th[1]], [th[2], 0, -th[0]], [-th[1], th[0], 0]])
        R = np.eye(3) + np.sin(ang) / ang * K + (1 - np.cos(ang)) / ang**2 * K @ K
        D = np.eye(4)
        D[:3, :3], D[:3, 3] = R, x[3:]
        T = D @ T
    E = np.linalg.inv(gt) @ T
    rot = np.degrees(np.arccos(np.clip((np.trace(E[:3, :3]) - 1) / 2, -1, 1)))
    print(f"from {name:12s}: t = {T[:3, 3].round(4)} m, error vs ground truth {np.linalg.norm(E[:3, 3]):.4f} m, "
          f"{rot:.4f} deg ({m.sum()} matches, median |r| {np.median(np.abs(r)):.4f} m)")
