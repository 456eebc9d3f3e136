// TUM RGB-D trajectory files: one pose a line, "t x y z qx qy qz qw" (quaternion w last), '#'
// comments. Used for ground_truth/trajectory.tum (t in TST seconds) and the odometry output, and
// read by evo and the TUM benchmark scripts.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "armap/types/pose.hpp"
#include "armap/io/file_handle.hpp"

namespace armap::io {

namespace detail {
class BufferedReader;
}

struct TumPose {
  double t_s = 0.0;
  Pose3d pose;
};

// Streaming reader with the tail contract. A malformed or non-finite line is an IoError
// "file:LINE: ...". A last line without '\n' is kept if it is a valid pose (files from other tools
// often lack the final newline) and is otherwise the truncated tail of a file cut mid-write.
// Quaternions are normalised on reading; a (near) zero one is an error.
class TumReader {
 public:
  explicit TumReader(const std::string& path);
  ~TumReader();
  TumReader(TumReader&&) noexcept;
  TumReader& operator=(TumReader&&) noexcept;

  bool next(TumPose& out);
  std::uint64_t records() const { return records_; }
  std::uint64_t truncated_tail_bytes() const { return truncated_tail_bytes_; }

 private:
  std::string path_;
  std::unique_ptr<detail::BufferedReader> in_;
  std::vector<std::string_view> tokens_;
  std::uint64_t line_ = 0;
  std::uint64_t records_ = 0;
  std::uint64_t truncated_tail_bytes_ = 0;
  bool done_ = false;
};

std::vector<TumPose> read_tum(const std::string& path);

// One line without '\n': t in seconds with exactly 6 decimals, rounded to the microsecond (TST is
// integer µs, so "1778578000.123456" is the stamp itself; the reader takes any number of
// decimals), the other values in the shortest form that reads back to the identical double,
// quaternion normalised, order qx qy qz qw. std::invalid_argument for non-finite values.
std::string format_tum_line(const TumPose& pose);

// Appending writer: creates (or truncates) the file and writes a "# t x y z qx qy qz qw" header.
class TumWriter {
 public:
  explicit TumWriter(const std::string& path);
  // IoError naming the file and pose number for non-finite values.
  void write(const TumPose& pose);
  void flush() { file_.flush(); }
  // fflush + fsync.
  void sync() { file_.sync(); }
  void close() { file_.close(); }
  std::uint64_t records() const { return records_; }

 private:
  FileHandle file_;
  std::string line_;
  std::uint64_t records_ = 0;
};

// Writes the whole trajectory and closes the file (reporting deferred write errors).
void write_tum(const std::string& path, const std::vector<TumPose>& poses);

}  // namespace armap::io
