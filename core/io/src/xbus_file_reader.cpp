#include "armap/io/xbus_file_reader.hpp"

namespace armap::io {

XbusFileReader::XbusFileReader(const std::string& path, std::size_t max_payload)
    : file_(path, FileHandle::Mode::kRead), framer_(max_payload), chunk_(std::size_t{1} << 16) {}

bool XbusFileReader::next(XbusMessage& out) {
  for (;;) {
    if (framer_.next(out)) return true;
    if (eof_) return false;
    const std::size_t got = file_.read(chunk_.data(), chunk_.size());
    if (got == 0) {
      eof_ = true;
      framer_.finish();
      continue;
    }
    framer_.push({chunk_.data(), got});
  }
}

}  // namespace armap::io
