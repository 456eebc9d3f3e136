// cos/sin of every RS-16 azimuth code (0.01 deg, 0..35999), computed once in double and stored as
// float pairs (288 KB, shared by all decoders: two lidars touch one table, not two).
#pragma once

#include <cstdint>

namespace armap::robosense::detail {

struct CosSin {
  float cos;
  float sin;
};

// Immutable after the first call (thread-safe static initialisation).
const CosSin* azimuth_cos_sin_table();

}  // namespace armap::robosense::detail
