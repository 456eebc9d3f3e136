// A KITTI velodyne scan (HDL-64E, KITTI's point order) as an armap::Scan with ring and firing time,
// so the per-ring feature extraction can run on it.
//
// KITTI stores each laser's returns consecutively, lasers from the top beam down, every laser
// sweeping azimuth counter-clockwise from the front (atan2(y, x) = 0) round to the front again.
// With the azimuth phi = atan2(y, x) taken in [0, 2 pi), a laser's phi rises from ~0 to ~2 pi, so a
// new laser starts where phi falls by more than pi between consecutive points (the LOAM-on-KITTI
// trick). Measured on seq 00 frames 0 and 1: exactly 64 rings, ring medians of elevation strictly
// decreasing from +2.6 to -23.7 deg, and at most 0.12 rad of backward jitter inside a ring, far
// from pi. A ring whose last returns are missing still ends with a drop (it restarts near 0). A
// drop within a ring's first 8 returns is the jitter of its first return, not a new ring.
//
// Rings are renumbered so 0 is the lowest beam (LidarPoint's convention). dt_ns is the azimuth's
// fraction of a 100 ms rotation (10 Hz), phi / (2 pi) * 1e8 ns: KITTI's scans are already motion-
// compensated, so this is not a true firing time; it orders a ring's points by azimuth, which is
// what FeatureExtractor needs.
#pragma once

#include <cstdint>

#include "armap/types/scan.hpp"
#include "armap/io/point_cloud.hpp"

namespace armap::io {

struct KittiRingStats {
  int rings = 0;             // rings found
  std::uint32_t points = 0;  // in the scan
};

// IoError-free: any cloud gives a scan; more than 128 rings (not KITTI's order) is a
// std::invalid_argument saying how many were found. Intensity is copied when present.
Scan kitti_scan_from_cloud(const PointCloud& cloud, TstUs stamp_tst_us = 0, KittiRingStats* stats = nullptr);

}  // namespace armap::io
