// KITTI velodyne scans (.bin): a bare array of little-endian float32 records, x y z reflectance
// (16 bytes a point, the odometry benchmark's files) or x y z only (12 bytes, what some
// re-distributions keep). No header, so the record size cannot be read from the file: the caller
// says which, or kAuto takes 16 when the size allows it and 12 otherwise.
#pragma once

#include <cstdint>
#include <string>

#include "armap/io/point_cloud.hpp"

namespace armap::io {

enum class KittiBinLayout : std::uint8_t { kAuto, kXyz, kXyzIntensity };

// Points in file order (KITTI's order carries the laser structure: kitti_rings.hpp), intensity
// present for the 16-byte layout. IoError for a missing file, a size that is not a multiple of
// the record size (saying both), a non-finite coordinate (naming the point); an empty file is an
// empty cloud. kAuto: a size that is a multiple of 16 but not of 12 reads as 16, of 12 but not
// of 16 as 12; a multiple of 48 (both) is ambiguous and reads as 16 only if every fourth float
// looks like a reflectance (finite, in [0, 1]) and as 12 otherwise.
PointCloud read_kitti_bin(const std::string& path, KittiBinLayout layout = KittiBinLayout::kAuto);

}  // namespace armap::io
