// Reads the messages of a raw Xbus file (imu.xbus) with the bundle tail contract: garbage and bad
// checksums are counted (the serial line produced them; they are part of the record), nothing in
// the content is an exception, and what follows the last valid message is the dropped tail
// (tail(), dropped_tail.hpp) when it is
//   - an incomplete final message, or
//   - the run of zero bytes ending the file (what a power loss on a journalling file system
//     leaves), together with a message it cut short (a preamble whose length reaches into it).
// Non-zero bytes before that run that start no cut message stay garbage: the line may have
// produced them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "armap/io/dropped_tail.hpp"
#include "armap/io/file_handle.hpp"
#include "armap/io/xbus_framer.hpp"

namespace armap::io {

class XbusFileReader {
 public:
  explicit XbusFileReader(const std::string& path, std::size_t max_payload = kXbusMaxPayload);

  bool next(XbusMessage& out);

  std::uint64_t records() const { return framer_.messages(); }
  // Bytes in no valid message and not in the tail (final once next() returned false).
  std::uint64_t garbage_bytes() const { return settled_ ? garbage_bytes_ : framer_.garbage_bytes(); }
  std::uint64_t bad_checksums() const { return framer_.bad_checksums(); }
  std::uint64_t truncated_tail_bytes() const { return tail_.bytes; }
  const DroppedTail& tail() const { return tail_; }
  const std::string& path() const { return file_.path(); }

 private:
  // At the end: decides where the tail starts (see above) and settles the garbage count.
  void settle_tail();

  FileHandle file_;
  XbusFramer framer_;
  std::size_t max_payload_;
  std::vector<std::uint8_t> chunk_;
  std::uint64_t size_ = 0, zero_start_ = 0;  // at open; zero_start_ = size_ when no zeros end the file
  bool eof_ = false;
  bool settled_ = false;
  std::uint64_t garbage_bytes_ = 0;
  DroppedTail tail_;
};

}  // namespace armap::io
