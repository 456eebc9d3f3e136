// Internal: what both cloud writers share: which columns a cloud is written with, the per-point
// rows in text or binary, and the buffered output (one write call per MiB, not per value).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "armap/io/byte_order.hpp"
#include "armap/io/file_handle.hpp"
#include "armap/io/point_cloud.hpp"
#include "scalar_type.hpp"

namespace armap::io::detail {

// The comment that carries PointCloud::stamp_tst_us ("# armap stamp_tst_us N" in PCD,
// "comment armap stamp_tst_us N" in PLY); the readers look for these two words.
inline constexpr std::string_view kStampKeyword = "armap stamp_tst_us";

// One value per point as it is written: its name in each format and its stored type.
struct CloudColumn {
  std::string_view pcd_name;  // PCL's names (normal_x ...)
  std::string_view ply_name;  // the names PLY tools expect (nx ...)
  ScalarType type;
};

class CloudOutput {
 public:
  // Checks the cloud before the file is created (a bad cloud leaves no file behind). `cloud` must
  // outlive this object.
  CloudOutput(const std::string& path, const PointCloud& cloud);

  // The columns in the order every point stores them: x y z, then whichever of the normals,
  // intensity, ring and time the cloud carries.
  const std::vector<CloudColumn>& columns() const { return columns_; }

  // "armap stamp_tst_us N (ISO 8601 ...)" for the header's comment line, "" without a stamp.
  std::string stamp_comment() const;

  // The header goes here before write_points_and_close().
  std::string& text() { return buf_; }

  // Appends every point in column order, as one text line of shortest round-trip numbers or as one
  // packed binary record, and closes the file.
  void write_points_and_close(bool ascii, bool big_endian);
  // PCL's binary_compressed: the points field by field (every x, then every y, ...), LZF-packed
  // after two little-endian u32 words, packed and unpacked size.
  void write_compressed_points_and_close();

 private:
  void ascii_row(std::size_t i);
  void binary_row(std::size_t i, bool big_endian);
  void f32(float v, bool big) { scalar<4>(big ? store_be_f32 : store_le_f32, v); }
  void f64(double v, bool big) { scalar<8>(big ? store_be_f64 : store_le_f64, v); }
  void u16(std::uint16_t v, bool big) { scalar<2>(big ? store_be16 : store_le16, v); }
  void u32(std::uint32_t v, bool big) { scalar<4>(big ? store_be32 : store_le32, v); }
  template <std::size_t N, typename T>
  void scalar(void (*store)(std::uint8_t*, T), T v) {
    std::uint8_t b[N];
    store(b, v);
    buf_.append(reinterpret_cast<const char*>(b), N);
  }
  void flush();

  static constexpr std::size_t kFlushAt = std::size_t{1} << 20;
  const PointCloud& cloud_;
  bool normals_, intensity_, ring_, observations_, time_;  // columns_, ascii_row and binary_row follow these
  std::vector<CloudColumn> columns_;
  FileHandle file_;
  std::string buf_;
};

}  // namespace armap::io::detail
