// A bundle's imu.xbus as the emulator plays it: the bytes up to the end of the last complete Xbus
// message (a tail cut off by a power loss is not sent: a real MTi-3 never sent it that way), and
// where each message ends. The emulator cuts the same bytes the same way (set_stream: each pulse
// sends one message together with whatever bytes stood before it), so chunk k, the answer to the
// k-th pulse, is bytes[chunk_begin(k), chunk_end[k]).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace armap::replay {

struct ImuStream {
  std::vector<std::uint8_t> bytes;
  std::vector<std::size_t> message_begin;  // offset of message k's preamble
  std::vector<std::size_t> chunk_end;      // offset just past message k
  std::uint64_t bytes_after_last_message = 0;  // a cut tail or trailing garbage: not played

  std::size_t messages() const { return chunk_end.size(); }
  std::size_t chunk_begin(std::size_t k) const { return k == 0 ? 0 : chunk_end[k - 1]; }
};

// Reads the file with the bundle readers' framing (io::XbusFileReader). Throws io::IoError when it
// cannot be read.
ImuStream load_imu_stream(const std::string& path);

}  // namespace armap::replay
