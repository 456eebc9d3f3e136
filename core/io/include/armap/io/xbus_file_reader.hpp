// Reads the messages of a raw Xbus file (imu.xbus) with the bundle tail contract: garbage and bad
// checksums are counted (the serial line produced them; they are part of the record), an incomplete
// final message is the truncated tail, and nothing in the content is an exception.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "armap/io/file_handle.hpp"
#include "armap/io/xbus_framer.hpp"

namespace armap::io {

class XbusFileReader {
 public:
  explicit XbusFileReader(const std::string& path, std::size_t max_payload = kXbusMaxPayload);

  bool next(XbusMessage& out);

  std::uint64_t records() const { return framer_.messages(); }
  std::uint64_t garbage_bytes() const { return framer_.garbage_bytes(); }
  std::uint64_t bad_checksums() const { return framer_.bad_checksums(); }
  std::uint64_t truncated_tail_bytes() const { return framer_.truncated_tail_bytes(); }
  const std::string& path() const { return file_.path(); }

 private:
  FileHandle file_;
  XbusFramer framer_;
  std::vector<std::uint8_t> chunk_;
  bool eof_ = false;
};

}  // namespace armap::io
