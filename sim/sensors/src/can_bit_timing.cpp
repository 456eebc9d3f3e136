#include "armap/sim/sensors/can_bit_timing.hpp"

#include <vector>

namespace armap::sim {
namespace {

// The unstuffed bits from SOF through the CRC sequence (34 + 8 * DLC of them).
std::vector<int> stuffed_region_bits(std::uint16_t id, std::uint8_t dlc, const std::uint8_t* data) {
  std::vector<int> bits;
  bits.reserve(34 + 8 * dlc);
  bits.push_back(0);  // SOF (dominant)
  for (int i = 10; i >= 0; --i) bits.push_back((id >> i) & 1);
  bits.push_back(0);  // RTR: data frame
  bits.push_back(0);  // IDE: standard id
  bits.push_back(0);  // r0
  for (int i = 3; i >= 0; --i) bits.push_back((dlc >> i) & 1);
  for (int b = 0; b < dlc; ++b)
    for (int i = 7; i >= 0; --i) bits.push_back((data[b] >> i) & 1);
  // CRC-15 (polynomial 0x4599) over SOF .. data.
  unsigned crc = 0;
  for (int bit : bits) {
    const unsigned next = static_cast<unsigned>(bit) ^ ((crc >> 14) & 1u);
    crc = (crc << 1) & 0x7FFFu;
    if (next) crc ^= 0x4599u;
  }
  for (int i = 14; i >= 0; --i) bits.push_back(static_cast<int>((crc >> i) & 1u));
  return bits;
}

}  // namespace

int can_stuff_bits(std::uint16_t id, std::uint8_t dlc, const std::uint8_t* data) {
  const std::vector<int> bits = stuffed_region_bits(id, dlc, data);
  int stuff = 0, run = 0, last = -1;
  for (int bit : bits) {
    if (bit == last) {
      ++run;
    } else {
      last = bit;
      run = 1;
    }
    if (run == 5) {  // the inserted complementary bit starts the next run
      ++stuff;
      last = 1 - last;
      run = 1;
    }
  }
  return stuff;
}

int can_frame_bits(std::uint16_t id, std::uint8_t dlc, const std::uint8_t* data) {
  return 47 + 8 * dlc + can_stuff_bits(id, dlc, data);
}

}  // namespace armap::sim
