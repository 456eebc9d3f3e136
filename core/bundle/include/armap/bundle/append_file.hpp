// An append-only file for the bundle's raw streams (imu.xbus, camera/captures.jsonl): buffered
// writes, flush() to hand bytes to the kernel, sync() to put them on the disk (fsync).
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>

namespace armap::bundle {

class AppendFile {
 public:
  // Creates the file (truncating only if `truncate`), or appends to an existing one.
  explicit AppendFile(const std::string& path, bool truncate = true);
  ~AppendFile();
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  void write(std::span<const std::uint8_t> bytes);
  void write(std::string_view text);
  void flush();
  void sync();
  std::uint64_t bytes() const { return bytes_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t bytes_ = 0;
};

}  // namespace armap::bundle
