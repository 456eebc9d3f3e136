#include "armap/bundle/append_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace armap::bundle {

AppendFile::AppendFile(const std::string& path, bool truncate) : path_(path) {
  file_ = std::fopen(path.c_str(), truncate ? "wb" : "ab");
  if (file_ == nullptr) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  if (!truncate) {
    std::fseek(file_, 0, SEEK_END);
    bytes_ = static_cast<std::uint64_t>(std::ftell(file_));
  }
}

AppendFile::~AppendFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void AppendFile::write(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
  }
  bytes_ += bytes.size();
}

void AppendFile::write(std::string_view text) {
  write(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

void AppendFile::flush() {
  if (std::fflush(file_) != 0) throw std::runtime_error(path_ + ": flush failed: " + std::strerror(errno));
}

void AppendFile::sync() {
  flush();
  if (::fsync(::fileno(file_)) != 0) throw std::runtime_error(path_ + ": fsync failed: " + std::strerror(errno));
}

}  // namespace armap::bundle
