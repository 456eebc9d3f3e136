#include <cmath>

#include "armap/io/io_error.hpp"
#include "armap/io/tum.hpp"
#include "buffered_reader.hpp"
#include "text_format.hpp"
#include "text_tokens.hpp"

namespace armap::io {

namespace {
constexpr std::size_t kMaxLine = 4096;
constexpr const char* kExpected = "expected 8 numbers 't x y z qx qy qz qw'";
// Below this norm the quaternion's direction is dominated by the text rounding of its components
// (~1e-9 to 1e-17), so normalising it would invent a rotation.
constexpr double kMinQuaternionNorm = 1e-6;

enum class LineKind { kPose, kSkip, kBad };

LineKind parse_line(std::string_view line, std::vector<std::string_view>& tokens, TumPose& out, std::string& why) {
  const std::string_view body = detail::trim(line);
  if (body.empty() || body.front() == '#') return LineKind::kSkip;
  detail::split_blanks(body, tokens);
  if (tokens.size() != 8) {
    why = std::string(kExpected) + ", found " + std::to_string(tokens.size()) + " fields";
    return LineKind::kBad;
  }
  double v[8];
  for (std::size_t i = 0; i < 8; ++i) {
    if (!detail::parse_double(tokens[i], v[i])) {
      why = std::string(kExpected) + ", field " + std::to_string(i + 1) + " " + detail::quoted(tokens[i]) +
            " is not a number";
      return LineKind::kBad;
    }
    if (!std::isfinite(v[i])) {
      why = "field " + std::to_string(i + 1) + " is not finite (" + std::string(tokens[i]) + ")";
      return LineKind::kBad;
    }
  }
  const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // Eigen's constructor takes w first
  if (q.norm() < kMinQuaternionNorm) {
    why = "quaternion (qx qy qz qw) is zero";
    return LineKind::kBad;
  }
  out.t_s = v[0];
  out.pose = Pose3d(q, Eigen::Vector3d(v[1], v[2], v[3]));
  return LineKind::kPose;
}

}  // namespace

TumReader::TumReader(const std::string& path)
    : path_(path), in_(std::make_unique<detail::BufferedReader>(FileHandle(path, FileHandle::Mode::kRead))) {}

TumReader::~TumReader() = default;
TumReader::TumReader(TumReader&&) noexcept = default;
TumReader& TumReader::operator=(TumReader&&) noexcept = default;

bool TumReader::next(TumPose& out) {
  std::string why;
  while (!done_) {
    std::string_view line;
    const detail::LineStatus status = in_->next_line(line, kMaxLine);
    if (status == detail::LineStatus::kEnd) break;
    if (status == detail::LineStatus::kTooLong) {
      done_ = true;
      throw IoError::at_line(path_, line_ + 1,
                             "line longer than " + std::to_string(kMaxLine) + " bytes (not a TUM file?)");
    }
    ++line_;
    const LineKind kind = parse_line(line, tokens_, out, why);
    if (status == detail::LineStatus::kUnterminated) {
      done_ = true;
      if (kind == LineKind::kBad) {
        truncated_tail_bytes_ = line.size();
        return false;
      }
    }
    if (kind == LineKind::kBad) {
      done_ = true;
      throw IoError::at_line(path_, line_, why);
    }
    if (kind == LineKind::kPose) {
      ++records_;
      return true;
    }
  }
  done_ = true;
  return false;
}

std::vector<TumPose> read_tum(const std::string& path) {
  TumReader reader(path);
  std::vector<TumPose> poses;
  TumPose pose;
  while (reader.next(pose)) poses.push_back(pose);
  return poses;
}

}  // namespace armap::io
