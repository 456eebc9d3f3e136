// MTData2 payload and Xbus framing (sensors.md §2.1, §2.4).
#include "armap/sim/sensors/mtdata2_encoder.hpp"

#include "armap/io/byte_order.hpp"
#include "armap/sim/sensors/mti3_simulator.hpp"

namespace armap::sim {
namespace {

void put_packet_header(std::vector<std::uint8_t>& out, std::uint16_t data_id, std::uint8_t size) {
  out.push_back(static_cast<std::uint8_t>(data_id >> 8));
  out.push_back(static_cast<std::uint8_t>(data_id));
  out.push_back(size);
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  std::uint8_t b[4];
  io::store_be32(b, v);
  out.insert(out.end(), b, b + 4);
}

void put_floats(std::vector<std::uint8_t>& out, const float* values, int n) {
  for (int i = 0; i < n; ++i) {
    std::uint8_t b[4];
    io::store_be_f32(b, values[i]);
    out.insert(out.end(), b, b + 4);
  }
}

}  // namespace

std::vector<std::uint8_t> encode_mtdata2_payload(const Mti3Sample& s) {
  std::vector<std::uint8_t> out;
  out.reserve(68);
  put_packet_header(out, kXdiPacketCounter, 2);
  out.push_back(static_cast<std::uint8_t>(s.packet_counter >> 8));
  out.push_back(static_cast<std::uint8_t>(s.packet_counter));
  put_packet_header(out, kXdiSampleTimeFine, 4);
  put_u32(out, s.sample_time_fine);
  put_packet_header(out, kXdiQuaternion, 16);
  put_floats(out, s.quaternion_wxyz.data(), 4);
  put_packet_header(out, kXdiAcceleration, 12);
  put_floats(out, s.acceleration_m_s2.data(), 3);
  put_packet_header(out, kXdiRateOfTurn, 12);
  put_floats(out, s.rate_of_turn_rad_s.data(), 3);
  put_packet_header(out, kXdiStatusWord, 4);
  put_u32(out, s.status_word);
  return out;
}

std::vector<std::uint8_t> xbus_frame(std::uint8_t mid, const std::vector<std::uint8_t>& payload) {
  // FA FF MID LEN [EXT_HI EXT_LO] DATA CS; the checksum makes the sum of everything after the
  // preamble 0 mod 256 (Xbus_insertChecksum). Extended length when the payload exceeds 254.
  std::vector<std::uint8_t> out;
  out.reserve(payload.size() + 7);
  out.push_back(0xFA);
  out.push_back(0xFF);
  out.push_back(mid);
  if (payload.size() <= 254) {
    out.push_back(static_cast<std::uint8_t>(payload.size()));
  } else {
    out.push_back(0xFF);
    out.push_back(static_cast<std::uint8_t>(payload.size() >> 8));
    out.push_back(static_cast<std::uint8_t>(payload.size()));
  }
  out.insert(out.end(), payload.begin(), payload.end());
  std::uint8_t sum = 0;
  for (std::size_t i = 1; i < out.size(); ++i) sum = static_cast<std::uint8_t>(sum + out[i]);
  out.push_back(static_cast<std::uint8_t>(0x100 - sum));
  return out;
}

}  // namespace armap::sim
