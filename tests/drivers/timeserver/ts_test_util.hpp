// Helpers shared by the timeserver tests: a scratch directory and raw frames built byte by byte.
#pragma once

#include <linux/can.h>
#include <stdlib.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "armap/test/scratch_dir.hpp"

namespace armap::timeserver::test {

struct TempDir : ::armap::test::ScratchDir {
  TempDir() : ScratchDir("armap-ts") {}
};

// A frame spelled out as on the wire: id (with SocketCAN flag bits), then the data bytes; the DLC
// is the number of bytes given unless `dlc` says otherwise.
inline struct can_frame raw_frame(std::uint32_t can_id, std::initializer_list<std::uint8_t> bytes, int dlc = -1) {
  struct can_frame f {};
  f.can_id = can_id;
  int i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  f.len = static_cast<std::uint8_t>(dlc < 0 ? i : dlc);
  return f;
}

}  // namespace armap::timeserver::test
