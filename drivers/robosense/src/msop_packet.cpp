#include "armap/robosense/msop_packet.hpp"

#include <algorithm>

#include "armap/robosense/rs16_protocol.hpp"
#include "armap/robosense/rs_timestamp.hpp"
#include "armap/io/byte_order.hpp"

namespace armap::robosense {

const char* to_string(MsopStatus status) {
  switch (status) {
    case MsopStatus::kOk:
      return "ok";
    case MsopStatus::kWrongLength:
      return "wrong length";
    case MsopStatus::kVelodynePacket:
      return "Velodyne packet";
    case MsopStatus::kHeliosMagic:
      return "Helios magic";
    case MsopStatus::kDifopOnMsopPort:
      return "DIFOP on MSOP port";
    case MsopStatus::kWrongMagic:
      return "wrong magic";
    case MsopStatus::kBadBlockFlag:
      return "bad block flag";
    case MsopStatus::kBadAzimuth:
      return "bad azimuth";
    case MsopStatus::kAzimuthSweep:
      return "azimuth sweep";
    case MsopStatus::kBadHeaderTime:
      return "bad header time";
    case MsopStatus::kBadTail:
      return "bad tail";
    case MsopStatus::kWaitingForDifop:
      return "waiting for DIFOP";
  }
  return "unknown";
}

std::string describe(const MsopCheck& check) {
  const std::string d = std::to_string(check.detail);
  switch (check.status) {
    case MsopStatus::kOk:
      return "valid RS-16 MSOP packet";
    case MsopStatus::kWrongLength:
      return d + "-byte payload: not an RS-16 MSOP packet (1248 bytes)";
    case MsopStatus::kVelodynePacket:
      return "1206-byte payload: a Velodyne VLP-16 packet, not RS-16 MSOP (1248 bytes)";
    case MsopStatus::kHeliosMagic:
      return "Helios MSOP magic: not an RS-16 (bytes 0..3 are 55 AA 05 5A, RS-16 MSOP starts 55 AA 05 0A 5A A5 50 A0)";
    case MsopStatus::kDifopOnMsopPort:
      return "DIFOP magic (A5 FF 00 5A ...) where an MSOP packet was expected";
    case MsopStatus::kWrongMagic:
      return "wrong magic: bytes 0..7 are not 55 AA 05 0A 5A A5 50 A0";
    case MsopStatus::kBadBlockFlag:
      return "block " + d + " does not start with FF EE";
    case MsopStatus::kBadAzimuth:
      return "block " + d + " azimuth above 35999 (0.01 deg units)";
    case MsopStatus::kAzimuthSweep:
      return "block azimuths sweep a full turn or more within one packet";
    case MsopStatus::kBadHeaderTime:
      return "header time (bytes 20..29) is not a valid date";
    case MsopStatus::kBadTail:
      return "tail bytes 1246..1247 are not 00 FF";
    case MsopStatus::kWaitingForDifop:
      return "no DIFOP with vertical angles yet (nominal angles not allowed)";
  }
  return "unknown MSOP status";
}

MsopCheck parse_msop_header(std::span<const std::uint8_t> bytes, MsopHeader& out) {
  if (bytes.size() != kPacketSize) {
    if (bytes.size() == kVelodyneDataPacketSize) return {MsopStatus::kVelodynePacket, static_cast<int>(bytes.size())};
    return {MsopStatus::kWrongLength, static_cast<int>(std::min<std::size_t>(bytes.size(), 0x7FFFFFFF))};
  }
  const std::uint8_t* p = bytes.data();
  if (!std::equal(kMsopMagic.begin(), kMsopMagic.end(), p)) {
    if (std::equal(kHeliosMsopMagic.begin(), kHeliosMsopMagic.end(), p)) return {MsopStatus::kHeliosMagic, 0};
    if (std::equal(kDifopMagic.begin(), kDifopMagic.end(), p)) return {MsopStatus::kDifopOnMsopPort, 0};
    return {MsopStatus::kWrongMagic, 0};
  }
  std::uint32_t sweep = 0;
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    const std::uint8_t* blk = p + kMsopFirstBlockOffset + kBlockSize * static_cast<std::size_t>(b);
    if (blk[0] != kBlockFlag0 || blk[1] != kBlockFlag1) return {MsopStatus::kBadBlockFlag, b};
    const std::uint16_t az = io::load_be16(blk + 2);
    if (az >= kAzimuthUnitsPerTurn) return {MsopStatus::kBadAzimuth, b};
    out.azimuth_cdeg[static_cast<std::size_t>(b)] = az;
    if (b > 0) {
      const int step = az - out.azimuth_cdeg[static_cast<std::size_t>(b - 1)];
      sweep += static_cast<std::uint32_t>(step < 0 ? step + kAzimuthUnitsPerTurn : step);
    }
  }
  // A real packet sweeps ~4.4 deg (or less than a turn across a blind zone); more means the
  // azimuths are not one rotor's consecutive positions.
  if (sweep >= kAzimuthUnitsPerTurn) return {MsopStatus::kAzimuthSweep, 0};
  if (p[kMsopTailOffset] != kMsopTail0 || p[kMsopTailOffset + 1] != kMsopTail1) return {MsopStatus::kBadTail, 0};
  RsTimestamp t;
  if (!parse_rs_timestamp(p + kMsopTimeOffset, t)) return {MsopStatus::kBadHeaderTime, 0};
  out.tst_us = t.tst_us;
  out.year = t.utc.year;
  out.sequence = io::load_be32(p + kMsopSequenceOffset);
  out.temperature_c = parse_rs_temperature_c(p + kMsopTemperatureOffset);
  return {MsopStatus::kOk, 0};
}

}  // namespace armap::robosense
