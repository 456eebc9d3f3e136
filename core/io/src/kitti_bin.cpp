#include "armap/io/kitti_bin.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "armap/io/io_error.hpp"

namespace armap::io {
namespace {

std::vector<std::uint8_t> read_all(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path, "no such file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw IoError(path, "cannot open");
  std::vector<std::uint8_t> bytes;
  std::uint8_t buf[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw IoError(path, "read failed");
  return bytes;
}

float float_at(const std::uint8_t* p) {
  const std::uint32_t bits = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                             (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
  float v = 0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// A multiple of 48 bytes fits both layouts; KITTI's reflectance is in [0, 1], an x/y/z every fourth
// float of a 12-byte file is not (in a scan some coordinate leaves [0, 1] within a few points).
bool looks_like_xyzi(const std::vector<std::uint8_t>& bytes) {
  for (std::size_t off = 12; off + 4 <= bytes.size(); off += 16) {
    const float v = float_at(bytes.data() + off);
    if (!(v >= 0.0f && v <= 1.0f)) return false;
  }
  return true;
}

}  // namespace

PointCloud read_kitti_bin(const std::string& path, KittiBinLayout layout) {
  const std::vector<std::uint8_t> bytes = read_all(path);
  if (layout == KittiBinLayout::kAuto) {
    const bool m12 = bytes.size() % 12 == 0, m16 = bytes.size() % 16 == 0;
    if (!m12 && !m16) {
      throw IoError(path, std::to_string(bytes.size()) +
                              " bytes is a multiple of neither 12 (x y z float32) nor 16 (x y z reflectance)");
    }
    layout = m16 && (!m12 || looks_like_xyzi(bytes)) ? KittiBinLayout::kXyzIntensity : KittiBinLayout::kXyz;
  }
  const std::size_t record = layout == KittiBinLayout::kXyzIntensity ? 16 : 12;
  if (bytes.size() % record != 0) {
    throw IoError(path, std::to_string(bytes.size()) + " bytes is not a multiple of the " + std::to_string(record) +
                            "-byte record (" + std::to_string(bytes.size() % record) + " bytes left over)");
  }
  const std::size_t n = bytes.size() / record;
  PointCloud cloud;
  cloud.points.resize(n);
  if (record == 16) cloud.intensity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = bytes.data() + i * record;
    const Eigen::Vector3f xyz(float_at(p), float_at(p + 4), float_at(p + 8));
    if (!xyz.allFinite()) throw IoError(path, "point " + std::to_string(i) + " has a non-finite coordinate");
    cloud.points[i] = xyz;
    if (record == 16) cloud.intensity[i] = float_at(p + 12);
  }
  return cloud;
}

}  // namespace armap::io
