// An owned C stdio stream whose every failure becomes an IoError naming the file.
//
// stdio rather than iostreams: fread/fwrite report short counts and errno precisely, and fileno()
// gives the descriptor fsync needs, which is the whole point of the writers' sync().
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace armap::io {

class FileHandle {
 public:
  enum class Mode { kRead, kCreate };  // kCreate: create or truncate, write only

  FileHandle() = default;
  FileHandle(const std::string& path, Mode mode);
  ~FileHandle();
  FileHandle(FileHandle&& other) noexcept;
  FileHandle& operator=(FileHandle&& other) noexcept;
  FileHandle(const FileHandle&) = delete;
  FileHandle& operator=(const FileHandle&) = delete;

  bool is_open() const { return file_ != nullptr; }
  const std::string& path() const { return path_; }

  // Reads up to n bytes; fewer only at end of file. A read error throws.
  std::size_t read(void* dst, std::size_t n);
  // Writes all n bytes or throws (disk full, I/O error).
  void write(const void* src, std::size_t n);
  void seek(std::uint64_t offset);
  std::uint64_t size() const;
  // Hands buffered bytes to the kernel.
  void flush();
  // flush() and fsync(): the bytes survive a power loss once this returns.
  void sync();
  // Closes and reports a deferred write error (NFS, delayed allocation); the destructor cannot.
  void close();

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
};

}  // namespace armap::io
