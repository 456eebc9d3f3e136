#include <cmath>
#include <stdexcept>

#include "armap/io/io_error.hpp"
#include "armap/io/tum.hpp"
#include "text_format.hpp"

namespace armap::io {

namespace {
void append_tum_line(std::string& out, const TumPose& p) {
  const Eigen::Vector3d& t = p.pose.translation();
  const Eigen::Quaterniond q = p.pose.rotation().normalized();
  const double values[8] = {p.t_s, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument("TUM pose has a non-finite value");
  }
  detail::append_fixed(out, p.t_s, 9);
  for (std::size_t i = 1; i < 8; ++i) {
    out.push_back(' ');
    detail::append_shortest(out, values[i]);
  }
}
}  // namespace

std::string format_tum_line(const TumPose& pose) {
  std::string s;
  append_tum_line(s, pose);
  return s;
}

TumWriter::TumWriter(const std::string& path) : file_(path, FileHandle::Mode::kCreate) {
  static constexpr char kHeader[] = "# t x y z qx qy qz qw\n";
  file_.write(kHeader, sizeof kHeader - 1);
}

void TumWriter::write(const TumPose& pose) {
  line_.clear();
  try {
    append_tum_line(line_, pose);
  } catch (const std::invalid_argument& e) {
    throw IoError(file_.path(), "pose " + std::to_string(records_ + 1) + ": " + e.what());
  }
  line_.push_back('\n');
  file_.write(line_.data(), line_.size());
  ++records_;
}

void write_tum(const std::string& path, const std::vector<TumPose>& poses) {
  TumWriter writer(path);
  for (const TumPose& p : poses) writer.write(p);
  writer.close();
}

}  // namespace armap::io
