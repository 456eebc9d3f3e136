#include "cloud_writer.hpp"

#include "armap/types/time.hpp"
#include "armap/io/io_error.hpp"
#include "text_format.hpp"

namespace armap::io::detail {

CloudOutput::CloudOutput(const std::string& path, const PointCloud& cloud)
    : cloud_(cloud),
      normals_(!cloud.normals.empty()),
      intensity_(!cloud.intensity.empty()),
      ring_(!cloud.ring.empty()),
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
  if (time_) f32(static_cast<float>(c.time_s[i]), big_endian);
}

void CloudOutput::flush() {
  file_.write(buf_.data(), buf_.size());
  buf_.clear();
}

}  // namespace armap::io::detail
