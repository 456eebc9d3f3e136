// A fuzz input as a file the readers can open by path, without touching the disk: a memfd
// (anonymous RAM-backed file) opened through /proc/self/fd/N. core/io's readers only take paths,
// and a memfd leaves nothing behind when a fuzzer is killed mid-run, unlike a temp file.
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace armap::fuzz {

class MemoryFile {
 public:
  MemoryFile(const std::uint8_t* data, std::size_t size) {
    fd_ = memfd_create("armap-fuzz", MFD_CLOEXEC);
    if (fd_ < 0) die("memfd_create");
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::write(fd_, data + done, size - done);
      if (n <= 0) die("write");
      done += static_cast<std::size_t>(n);
    }
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  // An empty file to be written through its path (e.g. by a writer under test).
  MemoryFile() : MemoryFile(nullptr, 0) {}
  ~MemoryFile() { ::close(fd_); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;

  const std::string& path() const { return path_; }

 private:
  // The harness itself failing is not a finding in the code under test: say so and stop.
  [[noreturn]] static void die(const char* what) {
    std::perror(what);
    std::abort();
  }
  int fd_ = -1;
  std::string path_;
};

}  // namespace armap::fuzz
