// Appending writer of candump -l logs (can.log in a capture bundle).
#pragma once

#include <cstdint>
#include <string>

#include "armap/io/candump_line.hpp"
#include "armap/io/file_handle.hpp"

namespace armap::io {

class CandumpWriter {
 public:
  // Creates (or truncates) the file.
  explicit CandumpWriter(const std::string& path);

  // Appends one line; std::invalid_argument for a record candump could not have written.
  void write(const CanLogRecord& record);
  void flush() { file_.flush(); }
  // fflush + fsync: every line written so far survives a power loss.
  void sync() { file_.sync(); }
  void close() { file_.close(); }

  std::uint64_t records() const { return records_; }
  std::uint64_t bytes() const { return bytes_; }
  const std::string& path() const { return file_.path(); }

 private:
  FileHandle file_;
  std::string line_;
  std::uint64_t records_ = 0;
  std::uint64_t bytes_ = 0;
};

}  // namespace armap::io
