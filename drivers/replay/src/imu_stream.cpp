#include "armap/replay/imu_stream.hpp"

#include "armap/io/io_error.hpp"
#include "armap/io/xbus_file_reader.hpp"
#include "armap/io/xbus_message.hpp"
#include "whole_file.hpp"

namespace armap::replay {

ImuStream load_imu_stream(const std::string& path) {
  ImuStream s;
  io::XbusFileReader reader(path);  // throws io::IoError naming the file
  s.bytes = detail::read_whole_file(path);
  io::XbusMessage m;
  std::size_t end = 0;
  while (reader.next(m)) {
    const auto begin = static_cast<std::size_t>(m.stream_offset);
    // FA BID MID LEN, two more length bytes when LEN says extended, the payload, the checksum.
    const bool extended = begin + 3 < s.bytes.size() && s.bytes[begin + 3] == io::kXbusExtendedLength;
    end = begin + (extended ? 6 : 4) + m.payload.size() + 1;
    s.message_begin.push_back(begin);
    s.chunk_end.push_back(end);
  }
  if (end > s.bytes.size()) throw io::IoError(path, "changed while it was read");
  s.bytes_after_last_message = s.bytes.size() - end;
  s.bytes.resize(end);
  return s;
}

}  // namespace armap::replay
