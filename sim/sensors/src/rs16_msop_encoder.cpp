// RS-16 MSOP packet (sensors.md §1.2): 42-byte header, 12 blocks of 100 bytes, index, tail.
#include <algorithm>
#include <cstring>

#include "armap/io/byte_order.hpp"
#include "armap/sim/sensors/rs16_packet_encoder.hpp"

namespace armap::sim {
namespace {

constexpr std::uint8_t kMsopMagic[8] = {0x55, 0xAA, 0x05, 0x0A, 0x5A, 0xA5, 0x50, 0xA0};
constexpr std::size_t kTimeOffset = 20;
constexpr std::size_t kLidarTypeOffset = 30;  // "LiDAR model" byte, 0x01 on the real RS-16
constexpr std::size_t kTemperatureOffset = 38;
constexpr std::size_t kSecondTemperatureOffset = 40;
constexpr std::size_t kFirstBlockOffset = 42;
constexpr std::size_t kBlockBytes = 100;
constexpr std::size_t kIndexOffset = 1242;
constexpr std::size_t kTailOffset = 1246;
// rs_driver calls bytes 40..41 reserved_3; the real unit sends E8 23 there next to A8 22 at
// 38..39, and its DIFOP carries both values (bytes 362..365), so it is a second board
// temperature, 2.5 degC above the first. We write it that way so the pair looks like the unit's.
constexpr double kSecondTemperatureAboveC = 2.5;

}  // namespace

std::array<std::uint8_t, kRs16PacketBytes> encode_msop(const Rs16MsopContent& content) {
  std::array<std::uint8_t, kRs16PacketBytes> out{};  // reserved bytes 8..19, 31..37 stay 0
  std::memcpy(out.data(), kMsopMagic, sizeof kMsopMagic);
  const auto time = encode_rs16_time(content.header_tst_us);
  std::copy(time.begin(), time.end(), out.begin() + kTimeOffset);
  out[kLidarTypeOffset] = 0x01;
  const auto t1 = encode_rs16_temperature(content.temperature_c);
  const auto t2 = encode_rs16_temperature(content.temperature_c + kSecondTemperatureAboveC);
  std::copy(t1.begin(), t1.end(), out.begin() + kTemperatureOffset);
  std::copy(t2.begin(), t2.end(), out.begin() + kSecondTemperatureOffset);

  for (int b = 0; b < kRs16BlocksPerPacket; ++b) {
    std::uint8_t* block = out.data() + kFirstBlockOffset + kBlockBytes * static_cast<std::size_t>(b);
    const Rs16Block& src = content.blocks[static_cast<std::size_t>(b)];
    block[0] = 0xFF;
    block[1] = 0xEE;
    io::store_be16(block + 2, static_cast<std::uint16_t>(src.azimuth_centideg % 36000));
    for (int c = 0; c < kRs16ChannelsPerBlock; ++c) {
      std::uint8_t* ch = block + 4 + 3 * c;
      const Rs16Channel& channel = src.channels[static_cast<std::size_t>(c)];
      io::store_be16(ch, channel.distance);
      ch[2] = channel.reflectivity;
    }
  }
  io::store_be32(out.data() + kIndexOffset, content.packet_index);
  out[kTailOffset] = 0x00;
  out[kTailOffset + 1] = 0xFF;
  return out;
}

}  // namespace armap::sim
