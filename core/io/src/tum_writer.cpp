#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "armap/io/io_error.hpp"
#include "armap/io/tum.hpp"
#include "text_format.hpp"

namespace armap::io {

namespace {

// t rounded to the microsecond and printed from integers, so a TST stamp (integer µs) reads back
// as written: "1778578000.123456", not the "1778578000.123456001" of its nearest double.
void append_microseconds(std::string& out, double t_s) {
  const double us = std::round(t_s * 1e6);
  if (!(std::abs(us) < 9e15)) {  // beyond 2^53 µs (285 years) the double has no µs left to print
    detail::append_fixed(out, t_s, 6);
    return;
  }
  const auto v = static_cast<std::int64_t>(us);
  const std::uint64_t mag = v < 0 ? static_cast<std::uint64_t>(-v) : static_cast<std::uint64_t>(v);
  if (v < 0) out.push_back('-');
  out += std::to_string(mag / 1'000'000);
  const std::string frac = std::to_string(mag % 1'000'000);
  out.push_back('.');
  out.append(6 - frac.size(), '0');
  out += frac;
}

void append_tum_line(std::string& out, const TumPose& p) {
  const Eigen::Vector3d& t = p.pose.translation();
  const Eigen::Quaterniond q = p.pose.rotation().normalized();
  const double values[8] = {p.t_s, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument("TUM pose has a non-finite value");
  }
  append_microseconds(out, p.t_s);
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
