#include "cloud_writer.hpp"

#include <lzf.h>

#include <cstring>
#include <limits>

#include "armap/types/time.hpp"
#include "armap/io/io_error.hpp"
#include "text_format.hpp"

namespace armap::io::detail {

CloudOutput::CloudOutput(const std::string& path, const PointCloud& cloud)
    : cloud_(cloud),
      normals_(!cloud.normals.empty()),
      intensity_(!cloud.intensity.empty()),
      ring_(!cloud.ring.empty()),
      observations_(!cloud.observations.empty()),
      time_(!cloud.time_s.empty()) {
  if (std::string why = point_cloud_problem(cloud); !why.empty()) throw IoError(path, "cannot write cloud: " + why);
  columns_ = {{"x", "x", ScalarType::kF32}, {"y", "y", ScalarType::kF32}, {"z", "z", ScalarType::kF32}};
  if (normals_) {
    columns_.push_back({"normal_x", "nx", ScalarType::kF32});
    columns_.push_back({"normal_y", "ny", ScalarType::kF32});
    columns_.push_back({"normal_z", "nz", ScalarType::kF32});
  }
  if (intensity_) columns_.push_back({"intensity", "intensity", ScalarType::kF32});
  if (ring_) columns_.push_back({"ring", "ring", ScalarType::kU16});
  if (observations_) columns_.push_back({"observations", "observations", ScalarType::kU32});
  if (time_) columns_.push_back({"t", "t", ScalarType::kF32});  // seconds from the stamp (point_cloud.hpp)
  file_ = FileHandle(path, FileHandle::Mode::kCreate);
  buf_.reserve(kFlushAt + 256);
}

std::string CloudOutput::stamp_comment() const {
  if (!cloud_.stamp_tst_us) return {};
  return std::string(kStampKeyword) + " " + std::to_string(*cloud_.stamp_tst_us) + " (" +
         format_iso8601(*cloud_.stamp_tst_us) + (time_ ? "; t = float32 seconds from it)" : ")");
}

void CloudOutput::write_points_and_close(bool ascii, bool big_endian) {
  for (std::size_t i = 0; i < cloud_.size(); ++i) {
    if (ascii) {
      ascii_row(i);
    } else {
      binary_row(i, big_endian);
    }
    if (buf_.size() >= kFlushAt) flush();
  }
  flush();
  file_.close();
}

void CloudOutput::write_compressed_points_and_close() {
  flush();  // the header
  std::size_t stride = 0;
  for (const CloudColumn& column : columns_) stride += scalar_size(column.type);
  const std::size_t n = cloud_.size();
  if (n > std::numeric_limits<std::uint32_t>::max() / stride) {
    throw IoError(file_.path(), "binary_compressed holds at most 4 GiB of points (u32 sizes): " + std::to_string(n) +
                                    " points of " + std::to_string(stride) + " bytes");
  }
  for (std::size_t i = 0; i < n; ++i) binary_row(i, false);
  // Rows to field-major blocks: column c of point i moves from i * stride + row_offset to
  // row_offset * n + i * size (the layout read_compressed() in pcd_reader.cpp expects).
  std::vector<std::uint8_t> fields(buf_.size());
  std::size_t row_offset = 0;
  for (const CloudColumn& column : columns_) {
    const std::size_t size = scalar_size(column.type);
    std::uint8_t* block = fields.data() + row_offset * n;
    for (std::size_t i = 0; i < n; ++i) std::memcpy(block + i * size, buf_.data() + i * stride + row_offset, size);
    row_offset += size;
  }
  buf_.clear();
  buf_.shrink_to_fit();
  // LZF grows incompressible data by at most one byte in 32, plus a few.
  std::vector<std::uint8_t> packed(fields.size() + fields.size() / 16 + 64);
  const unsigned int packed_size =
      fields.empty() ? 0
                     : lzf_compress(fields.data(), static_cast<unsigned int>(fields.size()), packed.data(),
                                    static_cast<unsigned int>(packed.size()));
  if (!fields.empty() && packed_size == 0) throw IoError(file_.path(), "LZF compression failed");
  std::uint8_t sizes[8];
  store_le32(sizes, packed_size);
  store_le32(sizes + 4, static_cast<std::uint32_t>(fields.size()));
  file_.write(sizes, sizeof sizes);
  file_.write(packed.data(), packed_size);
  file_.close();
}

void CloudOutput::ascii_row(std::size_t i) {
  const PointCloud& c = cloud_;
  auto put = [&](auto v, bool first = false) {
    if (!first) buf_.push_back(' ');
    append_shortest(buf_, v);
  };
  put(c.points[i].x(), true);
  put(c.points[i].y());
  put(c.points[i].z());
  if (normals_) {
    put(c.normals[i].x());
    put(c.normals[i].y());
    put(c.normals[i].z());
  }
  if (intensity_) put(c.intensity[i]);
  if (ring_) put(c.ring[i]);
  if (observations_) put(c.observations[i]);
  if (time_) put(static_cast<float>(c.time_s[i]));
  buf_.push_back('\n');
}

void CloudOutput::binary_row(std::size_t i, bool big_endian) {
  const PointCloud& c = cloud_;
  for (int k = 0; k < 3; ++k) f32(c.points[i][k], big_endian);
  if (normals_) {
    for (int k = 0; k < 3; ++k) f32(c.normals[i][k], big_endian);
  }
  if (intensity_) f32(c.intensity[i], big_endian);
  if (ring_) u16(c.ring[i], big_endian);
  if (observations_) u32(c.observations[i], big_endian);
  if (time_) f32(static_cast<float>(c.time_s[i]), big_endian);
}

void CloudOutput::flush() {
  file_.write(buf_.data(), buf_.size());
  buf_.clear();
}

}  // namespace armap::io::detail
