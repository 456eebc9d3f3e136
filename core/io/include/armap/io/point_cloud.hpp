// The point cloud that PLY and PCD files are read into and written from.
//
// Structure of arrays: an empty vector means the field is absent; a present field has one entry
// per point. Readers keep points as stored (NaN points of organised clouds included).
//
// Time (docs/file-formats.md): every cloud armap writes carries its instant as stamp_tst_us, an
// integer in a header comment, and per point `t`, float32 seconds from that stamp. float32 keeps
// 8 ns over a 0.1 s sweep and survives PCL's filters, Open3D's tensor reader and CloudCompare's
// 32-bit scalar fields; an absolute epoch time in float32 would be one value for every point.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace armap::io {

struct PointCloud {
  std::vector<Eigen::Vector3f> points;   // m
  std::vector<Eigen::Vector3f> normals;  // unit vectors
  std::vector<float> intensity;          // sensor units, as stored
  std::vector<std::uint16_t> ring;       // laser index
  // How many scans saw the point (a fused map's voxel: the N of paper eq. 10); uint32
  // "observations" in PLY and PCD, a scalar field CloudCompare shows and filters on.
  std::vector<std::uint32_t> observations;
  // s from stamp_tst_us when the file has one; otherwise as the producer stored it (absolute TST
  // seconds in armap's files before the stamp, relative in others'; double, so neither loses bits).
  std::vector<double> time_s;
  std::optional<std::int64_t> stamp_tst_us;  // the header's "armap stamp_tst_us N" comment

  std::size_t size() const { return points.size(); }
};

// Beyond this, a time is not relative to the stamp (TST seconds are ~1.8e9): float32 would keep
// less than 8 ms of it, so the writers refuse it instead of flattening every point to one value.
inline constexpr double kMaxRelativeTimeS = 1e5;

// Empty when every present field has points.size() entries and every time is within
// ±kMaxRelativeTimeS (or NaN); otherwise what is wrong ("9 intensity values for 10 points").
// The writers refuse such clouds with this text.
std::string point_cloud_problem(const PointCloud& cloud);

}  // namespace armap::io
