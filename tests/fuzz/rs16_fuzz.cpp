// Fuzz target: drivers/robosense, the RS-16 MSOP/DIFOP decoders and the stream that assembles
// scans from them (what every lidar datagram of the rig goes through).
//
// Byte 0 is the configuration: bits 0-1 the mode, bits 2-3 the return mode (0 strongest, 1 last,
// 2+ dual), bit 4 allow nominal angles, bits 5-6 the rpm (300/600/1200/600). Then:
//   mode 0: one MSOP payload for MsopDecoder::decode (nominal calibration);
//   mode 1: one DIFOP payload for parse_difop;
//   mode 2, 3: a datagram stream for Rs16Stream, records of [kind: even MSOP, odd DIFOP]
//              [length u16 LE] [payload], the last one cut at the input's end.
// Invariants besides "no crash, no sanitizer report":
//   - a decoded packet accounts for all 12 x 32 returns: points + no return + out of range = 384,
//     and every point is finite with its ring in 0..15 and the rig's lidar id;
//   - a DIFOP whose angle table is usable has every angle within the plausible +-25 deg;
//   - the stream counts every packet exactly once (accepted + rejected = fed), the reorder window
//     drops no more packets than it accepted (duplicates + late <= accepted), and every scan it
//     hands out holds finite points of its lidar.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/robosense/difop_packet.hpp"
#include "armap/robosense/msop_decoder.hpp"
#include "armap/robosense/rs16_calibration.hpp"
#include "armap/robosense/rs16_stream.hpp"
#include "fuzz_check.hpp"

namespace {

using namespace armap::robosense;
using armap::config::ReturnMode;

constexpr std::uint8_t kLidarId = 1;

armap::config::LidarConfig lidar_config(std::uint8_t config) {
  armap::config::LidarConfig lidar;
  lidar.id = "lidar_fuzz";
  lidar.model = "RS-16";
  const int mode = (config >> 2) & 3;
  lidar.return_mode = mode == 0 ? ReturnMode::kStrongest : mode == 1 ? ReturnMode::kLast : ReturnMode::kDual;
  static constexpr std::array<int, 4> kRpm{300, 600, 1200, 600};
  lidar.rpm = kRpm[(config >> 5) & 3];
  lidar.lidar_ip = "192.168.1.200";
  lidar.host_ip = "192.168.1.102";
  // The rig's nominal table (rig.yaml), degrees to radians.
  static constexpr std::array<double, 16> kDeg{-15, -13, -11, -9, -7, -5, -3, -1, 15, 13, 11, 9, 7, 5, 3, 1};
  for (std::size_t i = 0; i < 16; ++i) lidar.nominal_vertical_angles_rad[i] = kDeg[i] * std::numbers::pi / 180.0;
  return lidar;
}

void check_point(const armap::LidarPoint& p) {
  FUZZ_CHECK(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.intensity));
  FUZZ_CHECK(p.ring < 16);
  FUZZ_CHECK(p.return_index < 2);
}

void fuzz_msop(std::uint8_t config, std::span<const std::uint8_t> payload) {
  const auto lidar = lidar_config(config);
  MsopDecoderConfig dc;
  dc.return_mode = lidar.return_mode;
  dc.rpm = lidar.rpm;
  dc.lidar_id = kLidarId;
  const MsopDecoder decoder(dc, make_calibration(lidar.nominal_vertical_angles_rad, 0.005, AngleSource::kNominal));
  MsopPacket packet;
  std::array<armap::LidarPoint, 384> points{};
  DecodeCounts counts;
  const MsopCheck check = decoder.decode(payload, packet, points.data(), counts);
  FUZZ_CHECK(!describe(check).empty());
  if (!check.ok()) return;
  FUZZ_CHECK(counts.points + counts.no_return + counts.out_of_range == 384);
  for (std::uint32_t i = 0; i < counts.points; ++i) {
    check_point(points[i]);
    FUZZ_CHECK(points[i].lidar_id == kLidarId);
  }
}

void fuzz_difop(std::span<const std::uint8_t> payload) {
  DifopInfo info;
  const DifopCheck check = parse_difop(payload, info);
  FUZZ_CHECK(!describe(check).empty());
  if (!check.ok() || info.angles_problem != AnglesProblem::kNone) return;
  for (const double a : info.vertical_angles_rad)
    FUZZ_CHECK(std::abs(a) <= kMaxPlausibleVerticalDeg * std::numbers::pi / 180.0);
  const Rs16Calibration cal = make_calibration(info.vertical_angles_rad, info.distance_lsb_m, AngleSource::kDifop);
  for (const auto ring : cal.ring) FUZZ_CHECK(ring < 16);
}

void fuzz_stream(std::uint8_t config, std::span<const std::uint8_t> records) {
  Rs16StreamOptions options;
  options.allow_nominal_angles = (config & 0x10) != 0;
  Rs16Stream stream(lidar_config(config), kLidarId, options);
  std::uint64_t msop_fed = 0, difop_fed = 0;
  armap::Scan scan;
  auto drain = [&] {
    while (stream.take_scan(scan)) {
      FUZZ_CHECK(scan.lidar_id == kLidarId);
      for (const auto& p : scan.points) {
        check_point(p);
        FUZZ_CHECK(p.lidar_id == kLidarId);
      }
    }
  };
  std::size_t at = 0;
  while (at + 3 <= records.size()) {
    const bool difop = (records[at] & 1) != 0;
    const std::size_t len =
        std::min<std::size_t>(records[at + 1] | (std::size_t{records[at + 2]} << 8), records.size() - at - 3);
    const auto payload = records.subspan(at + 3, len);
    at += 3 + len;
    if (difop) {
      stream.on_difop(payload);
      ++difop_fed;
    } else {
      stream.on_msop(payload);
      ++msop_fed;
    }
    drain();
  }
  stream.finish();
  drain();
  const Rs16Counters& c = stream.counters();
  FUZZ_CHECK(c.msop_accepted + c.msop_rejected_total() == msop_fed);
  FUZZ_CHECK(c.duplicate_packets + c.late_packets <= c.msop_accepted);
  FUZZ_CHECK(c.reordered_packets <= c.msop_accepted);
  FUZZ_CHECK(c.difop_accepted + c.difop_rejected_total() == difop_fed);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t config = data[0];
  const std::span<const std::uint8_t> rest(data + 1, size - 1);
  switch (config & 3) {
    case 0:
      fuzz_msop(config, rest);
      break;
    case 1:
      fuzz_difop(rest);
      break;
    default:
      fuzz_stream(config, rest);
      break;
  }
  return 0;
}
