// How long a classic CAN 2.0A data frame occupies the bus: 47 fixed bits (SOF, 11-bit id, RTR,
// IDE, r0, DLC, CRC-15, delimiters, ACK, EOF, intermission) + 8 * DLC data bits + the stuff bits
// that the frame's actual content needs (a complementary bit after every 5 equal bits from SOF to
// the end of the CRC), as ISO 11898-1 defines them.
#pragma once

#include <cstdint>

namespace armap::sim {

inline constexpr int kCanBitrate = 500'000;  // rig.md: can0 at 500 kbit/s
inline constexpr int kCanBitTimeUs = 1'000'000 / kCanBitrate;

// Stuff bits of the frame (0 .. ~24 for 8 data bytes).
int can_stuff_bits(std::uint16_t id, std::uint8_t dlc, const std::uint8_t* data);
// Total bits on the bus including the 3-bit intermission.
int can_frame_bits(std::uint16_t id, std::uint8_t dlc, const std::uint8_t* data);

}  // namespace armap::sim
