#include "armap/io/file_handle.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "armap/io/io_error.hpp"

namespace armap::io {

namespace {
[[noreturn]] void fail(const std::string& path, const char* action, int err) {
  throw IoError(path, std::string(action) + ": " + std::strerror(err));
}
}  // namespace

FileHandle::FileHandle(const std::string& path, Mode mode) : path_(path) {
  // "e" = O_CLOEXEC so the daemon's child processes never inherit an open bundle file.
  file_ = std::fopen(path.c_str(), mode == Mode::kRead ? "rbe" : "wbe");
  if (file_ == nullptr) fail(path, mode == Mode::kRead ? "cannot open for reading" : "cannot create", errno);
  // A directory opens fine with fopen("r") on Linux and fails only at the first read; say it now.
  struct stat st {};
  if (::fstat(::fileno(file_), &st) == 0 && S_ISDIR(st.st_mode)) {
    std::fclose(file_);
    file_ = nullptr;
    fail(path, "cannot open", EISDIR);
  }
}

FileHandle::~FileHandle() {
  if (file_ != nullptr) std::fclose(file_);
}

FileHandle::FileHandle(FileHandle&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)), path_(std::move(other.path_)) {}

FileHandle& FileHandle::operator=(FileHandle&& other) noexcept {
  if (this != &other) {
    if (file_ != nullptr) std::fclose(file_);
    file_ = std::exchange(other.file_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

std::size_t FileHandle::read(void* dst, std::size_t n) {
  if (n == 0) return 0;
  const std::size_t got = std::fread(dst, 1, n, file_);
  if (got < n && std::ferror(file_) != 0) fail(path_, "read failed", errno);
  return got;
}

void FileHandle::write(const void* src, std::size_t n) {
  if (n == 0) return;
  if (std::fwrite(src, 1, n, file_) != n) fail(path_, "write failed", errno);
}

void FileHandle::seek(std::uint64_t offset) {
  if (::fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0) fail(path_, "seek failed", errno);
}

std::uint64_t FileHandle::size() const {
  struct stat st {};
  if (::fstat(::fileno(file_), &st) != 0) fail(path_, "fstat failed", errno);
  return static_cast<std::uint64_t>(st.st_size);
}

void FileHandle::flush() {
  if (std::fflush(file_) != 0) fail(path_, "flush failed", errno);
}

void FileHandle::sync() {
  flush();
  if (::fsync(::fileno(file_)) != 0) fail(path_, "fsync failed", errno);
}

void FileHandle::close() {
  if (file_ == nullptr) return;
  std::FILE* f = std::exchange(file_, nullptr);
  if (std::fclose(f) != 0) fail(path_, "close failed", errno);
}

}  // namespace armap::io
