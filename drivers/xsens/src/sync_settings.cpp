#include "armap/xsens/sync_settings.hpp"

#include <stdexcept>

#include "armap/io/byte_order.hpp"

namespace armap::xsens {

std::array<std::uint8_t, kSyncSettingBytes> encode_sync_setting(const SyncSetting& s) {
  std::array<std::uint8_t, kSyncSettingBytes> b{};
  b[0] = s.function;
  b[1] = s.line;
  b[2] = s.polarity;
  b[3] = s.trigger_once;
  io::store_be16(b.data() + 4, s.skip_first);
  io::store_be16(b.data() + 6, s.skip_factor);
  io::store_be16(b.data() + 8, s.pulse_width);
  io::store_be16(b.data() + 10, s.offset_100us);
  return b;
}

std::optional<SyncSetting> parse_sync_setting(std::span<const std::uint8_t> b) {
  if (b.size() != kSyncSettingBytes) return std::nullopt;
  SyncSetting s;
  s.function = b[0];
  s.line = b[1];
  s.polarity = b[2];
  s.trigger_once = b[3];
  s.skip_first = io::load_be16(b.data() + 4);
  s.skip_factor = io::load_be16(b.data() + 6);
  s.pulse_width = io::load_be16(b.data() + 8);
  s.offset_100us = io::load_be16(b.data() + 10);
  return s;
}

SyncSetting sync_setting_from_rig(const std::string& function, const std::string& line, const std::string& polarity,
                                  std::uint32_t delay_us) {
  SyncSetting s;
  if (function != "send_latest") {
    throw std::invalid_argument("imu.sync.function '" + function +
                                "': the MTi-3 offers only send_latest (sensors.md §2.5)");
  }
  if (line == "in1") {
    s.line = sync_line::kIn1;
  } else if (line == "req_data") {
    s.line = sync_line::kReqData;
  } else {
    throw std::invalid_argument("imu.sync.line '" + line + "': expected in1 or req_data");
  }
  if (polarity == "rising") {
    s.polarity = sync_polarity::kRising;
  } else if (polarity == "falling") {
    s.polarity = sync_polarity::kFalling;
  } else if (polarity == "both") {
    s.polarity = sync_polarity::kBoth;
  } else {
    throw std::invalid_argument("imu.sync.polarity '" + polarity + "': expected rising, falling or both");
  }
  // FMT1000 datasheet: SendLatest delay in 100 µs units, 0..60000.
  if (delay_us % 100 != 0 || delay_us / 100 > 60000) {
    throw std::invalid_argument("imu.sync.delay_us " + std::to_string(delay_us) +
                                ": must be a multiple of 100 µs and at most 6000000");
  }
  s.offset_100us = static_cast<std::uint16_t>(delay_us / 100);
  return s;
}

}  // namespace armap::xsens
