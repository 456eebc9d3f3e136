// A whole file's bytes (imu.xbus, of a bundle and of a recording: tens of kB a minute).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "armap/io/file_handle.hpp"

namespace armap::replay::detail {

// Throws io::IoError naming the file.
inline std::vector<std::uint8_t> read_whole_file(const std::string& path) {
  io::FileHandle f(path, io::FileHandle::Mode::kRead);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(f.size()));
  bytes.resize(f.read(bytes.data(), bytes.size()));
  return bytes;
}

}  // namespace armap::replay::detail
