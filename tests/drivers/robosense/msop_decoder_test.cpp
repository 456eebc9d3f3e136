// MsopDecoder against an independent double-precision evaluation of sensors.md §1.3-1.4: geometry,
// per-point time, azimuth interpolation (inside a block, last block, blind zone), dual return,
// rings, range window, and hostile bytes.
#include "armap/robosense/msop_decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "rs16_test_packets.hpp"

namespace armap::robosense {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRx = 0.03825;

std::array<double, 16> real_angles_rad() {
  std::array<double, 16> a{};
  for (std::size_t i = 0; i < 16; ++i) a[i] = test::kRealPitch[i] * 1e-4 * (i < 8 ? -1.0 : 1.0) * kDeg;
  return a;
}

MsopDecoder make_decoder(config::ReturnMode mode = config::ReturnMode::kStrongest, double lsb = 0.005) {
  MsopDecoderConfig c;
  c.return_mode = mode;
  c.lidar_id = 3;
  return MsopDecoder(c, make_calibration(real_angles_rad(), lsb, AngleSource::kDifop));
}

// Horizontal direction of a point: both terms of x and y share cos(az), sin(az) (§1.4).
double point_azimuth_cdeg(const LidarPoint& p) {
  double a = std::atan2(-static_cast<double>(p.y), static_cast<double>(p.x)) / kDeg * 100.0;
  return a < 0 ? a + 36000.0 : a;
}

struct Decoded {
  MsopCheck check;
  MsopPacket packet;
  std::vector<LidarPoint> points;
  DecodeCounts counts;
};

Decoded run(const MsopDecoder& d, const std::vector<std::uint8_t>& bytes) {
  Decoded r;
  r.points.resize(384);
  r.check = d.decode(bytes, r.packet, r.points.data(), r.counts);
  r.points.resize(r.counts.points);
  return r;
}

TEST(MsopDecoder, SingleReturnGeometryAndTime) {
  const MsopDecoder d = make_decoder();
  auto b = test::make_msop(35800, 40, 0, 1);  // wraps through 0 within the packet
  for (int blk = 0; blk < 12; ++blk) {
    for (int c = 0; c < 32; ++c)
      test::set_channel(b, blk, c, 400 + 37 * static_cast<unsigned>(blk * 32 + c) % 20000, 7);
  }
  const Decoded r = run(d, b);
  ASSERT_TRUE(r.check.ok());
  ASSERT_EQ(r.points.size(), 384u);
  const auto angles = real_angles_rad();
  for (int blk = 0; blk < 12; ++blk) {
    const double az0 = (35800 + 40 * blk) % 36000;
    for (int c = 0; c < 32; ++c) {
      const LidarPoint& p = r.points[static_cast<std::size_t>(blk * 32 + c)];
      const int laser = c % 16;
      const double firing_us = 2.8 * laser + (c >= 16 ? 55.5 : 0.0);
      EXPECT_EQ(p.dt_ns, std::lround((111.0 * blk + firing_us) * 1000)) << blk << " " << c;
      // Every block steps 40 here, the last block uses the theoretical 40 too.
      const double az_cdeg = az0 + 40.0 * firing_us / 111.0;
      const double a = std::round(az_cdeg) * 0.01 * kDeg;  // decoder's 0.01 deg table
      const double dist = (400 + 37 * static_cast<unsigned>(blk * 32 + c) % 20000) * 0.005;
      const double w = angles[static_cast<std::size_t>(laser)];
      const double x = dist * std::cos(w) * std::cos(a) + kRx * std::cos(a);
      const double y = -dist * std::cos(w) * std::sin(a) - kRx * std::sin(a);
      const double z = dist * std::sin(w);
      // float arithmetic: a few ulps of ~100 m.
      EXPECT_NEAR(p.x, x, 2e-5 * (1 + dist)) << blk << " " << c;
      EXPECT_NEAR(p.y, y, 2e-5 * (1 + dist)) << blk << " " << c;
      EXPECT_NEAR(p.z, z, 2e-5 * (1 + dist)) << blk << " " << c;
      EXPECT_EQ(p.intensity, 7.0f);
      EXPECT_EQ(p.lidar_id, 3);
      EXPECT_EQ(p.return_index, 0);
      EXPECT_EQ(p.ring, laser < 8 ? laser : 23 - laser);  // lasers 8..15 -> rings 15..8
    }
  }
}

TEST(MsopDecoder, InterpolatesWithTheMeasuredStepAndTheoreticalForTheLastBlock) {
  const MsopDecoder d = make_decoder();
  // Measured steps of 30 (a slow rotor): blocks 0..10 interpolate with 30, block 11 with 40.
  const Decoded r = run(d, test::make_msop(1000, 30, 2000, 1));
  ASSERT_TRUE(r.check.ok());
  for (int blk : {0, 5, 10, 11}) {
    const double step = blk == 11 ? 40.0 : 30.0;
    for (int c : {0, 15, 16, 31}) {
      const double firing_us = 2.8 * (c % 16) + (c >= 16 ? 55.5 : 0.0);
      const double want = 1000 + 30.0 * blk + step * firing_us / 111.0;
      EXPECT_NEAR(point_azimuth_cdeg(r.points[static_cast<std::size_t>(blk * 32 + c)]), want, 0.51) << blk << " " << c;
    }
  }
}

TEST(MsopDecoder, BlindZoneUsesTheoreticalStepAndSweepTime) {
  const MsopDecoder d = make_decoder();
  auto b = test::make_msop(1000, 40, 2000, 1);
  // FOV blind zone between blocks 5 and 6: 90 deg jump.
  for (int k = 6; k < 12; ++k) test::set_block_azimuth(b, k, 1000 + 40 * 5 + 9000 + 40 * static_cast<unsigned>(k - 6));
  const Decoded r = run(d, b);
  ASSERT_TRUE(r.check.ok());
  EXPECT_EQ(r.packet.block_step_cdeg[5], 40);
  // Block 5 channel 31 is interpolated with the nominal 40, not the 9000 gap.
  EXPECT_NEAR(point_azimuth_cdeg(r.points[5 * 32 + 31]), 1200 + 40 * 97.5 / 111.0, 0.51);
  // Block 6 fires when the rotor has swept the 9000 (0.01 deg) gap at 40 per 111 us.
  EXPECT_EQ(r.packet.block_offset_ns[6], 5 * 111000 + 9000 * 111000 / 40);
  EXPECT_EQ(r.points[6 * 32].dt_ns, 5 * 111000 + 9000 * 111000 / 40);
  EXPECT_EQ(r.packet.block_offset_ns[7], r.packet.block_offset_ns[6] + 111000);
}

TEST(MsopDecoder, DualReturn) {
  const MsopDecoder d = make_decoder(config::ReturnMode::kDual);
  EXPECT_EQ(d.theoretical_block_step_cdeg(), 20);
  auto b = test::make_msop(500, 20, 2000, 1);
  for (int blk = 0; blk < 12; ++blk) {
    for (int c = 16; c < 32; ++c) test::set_channel(b, blk, c, 3000, 9);  // second return farther
  }
  const Decoded r = run(d, b);
  ASSERT_TRUE(r.check.ok());
  ASSERT_EQ(r.points.size(), 384u);
  for (int blk = 0; blk < 12; ++blk) {
    for (int c = 0; c < 16; ++c) {
      const LidarPoint& first = r.points[static_cast<std::size_t>(blk * 32 + c)];
      const LidarPoint& second = r.points[static_cast<std::size_t>(blk * 32 + c + 16)];
      EXPECT_EQ(first.return_index, 0);
      EXPECT_EQ(second.return_index, 1);
      EXPECT_EQ(first.dt_ns, blk * 55500 + 2800 * c);
      EXPECT_EQ(second.dt_ns, first.dt_ns);
      EXPECT_EQ(first.ring, second.ring);
      EXPECT_NEAR(point_azimuth_cdeg(first), 500 + 20.0 * blk + 20.0 * 2.8 * c / 55.5, 0.51);
      EXPECT_NEAR(point_azimuth_cdeg(second), point_azimuth_cdeg(first), 1e-3);
      EXPECT_NEAR(std::hypot(second.x, second.y, second.z), std::hypot(first.x, first.y, first.z) + 5.0f, 0.01);
    }
  }
}

TEST(MsopDecoder, RangeWindowAndNoReturn) {
  MsopDecoderConfig c;
  c.range_min_m = 0.4;
  c.range_max_m = 150.0;
  const MsopDecoder d(c, make_calibration(real_angles_rad(), 0.005, AngleSource::kDifop));
  auto b = test::make_msop(0, 40, 2000, 1);
  test::set_channel(b, 0, 0, 0xFFFF, 0);  // no return
  test::set_channel(b, 0, 1, 79, 1);      // 0.395 m < 0.4
  test::set_channel(b, 0, 2, 80, 2);      // 0.400 m, inclusive
  test::set_channel(b, 0, 3, 30000, 3);   // 150.000 m, inclusive
  test::set_channel(b, 0, 4, 30001, 4);   // 150.005 m
  test::set_channel(b, 0, 5, 0, 5);       // zero
  const Decoded r = run(d, b);
  EXPECT_EQ(r.counts.no_return, 1u);
  EXPECT_EQ(r.counts.out_of_range, 3u);
  EXPECT_EQ(r.counts.points, 380u);
  EXPECT_EQ(r.points[0].intensity, 2.0f);  // channel 2 is the first kept point
  EXPECT_NEAR(std::hypot(static_cast<double>(r.points[0].x) - kRx, static_cast<double>(r.points[0].y),
                         static_cast<double>(r.points[0].z)),
              0.4, 1e-3);
}

TEST(MsopDecoder, CentimetreLsb) {
  const MsopDecoder d = make_decoder(config::ReturnMode::kStrongest, 0.01);
  const Decoded r = run(d, test::make_msop(0, 40, 1000, 1));
  ASSERT_EQ(r.points.size(), 384u);
  const LidarPoint& p = r.points[0];
  EXPECT_NEAR(p.z, 10.0 * std::sin(real_angles_rad()[0]), 1e-4);
}

TEST(MsopDecoder, ReferenceTimeShiftsEveryPoint) {
  const MsopDecoder d = make_decoder();
  const auto b = test::make_msop(0, 40, 1000, 1);
  MsopPacket packet;
  ASSERT_TRUE(d.inspect(b, packet).ok());
  std::vector<LidarPoint> a(384), c(384);
  d.decode_blocks(packet, 0, 12, packet.header.tst_us, a.data());
  const DecodeCounts n = d.decode_blocks(packet, 3, 12, packet.header.tst_us - 250, c.data());
  ASSERT_EQ(n.points, 9u * 32u);
  for (std::size_t i = 0; i < n.points; ++i) EXPECT_EQ(c[i].dt_ns, a[3 * 32 + i].dt_ns + 250000);
}

TEST(MsopDecoder, RejectedPacketWritesNoPoints) {
  const MsopDecoder d = make_decoder();
  auto b = test::make_msop(0, 40, 1000, 1);
  b[42 + 100 * 4] = 0;  // block 4 flag
  const Decoded r = run(d, b);
  EXPECT_EQ(r.check.status, MsopStatus::kBadBlockFlag);
  EXPECT_EQ(r.counts.points, 0u);
}

// Every return mode the rig file can name (rig.md: strongest, last, dual): the firing timing,
// rings and return indices of each, and hostile channel bytes.
class MsopDecoderByReturnMode : public ::testing::TestWithParam<config::ReturnMode> {
 protected:
  bool dual() const { return GetParam() == config::ReturnMode::kDual; }
};

// Single return: 16 lasers twice per block, 55.5 us apart (sequence A, B), blocks 111 us apart.
// Dual: one sequence per block, channels 16..31 the second return of lasers 0..15, blocks 55.5 us.
TEST_P(MsopDecoderByReturnMode, TimesRingsAndReturnsFollowTheFiringOrder) {
  const MsopDecoder d = make_decoder(GetParam());
  EXPECT_EQ(d.theoretical_block_step_cdeg(), dual() ? 20 : 40);
  EXPECT_EQ(d.block_duration_ns(), dual() ? 55500 : 111000);
  const Decoded r = run(d, test::make_msop(500, dual() ? 20 : 40, 2000, 1));
  ASSERT_TRUE(r.check.ok());
  ASSERT_EQ(r.points.size(), 384u);
  for (int blk = 0; blk < 12; ++blk) {
    for (int c = 0; c < 32; ++c) {
      const LidarPoint& p = r.points[static_cast<std::size_t>(blk * 32 + c)];
      const int laser = c % 16;
      const double firing_us = dual() ? 55.5 * blk + 2.8 * laser : 111.0 * blk + 2.8 * laser + (c >= 16 ? 55.5 : 0.0);
      EXPECT_EQ(p.dt_ns, std::lround(firing_us * 1000)) << blk << " " << c;
      EXPECT_EQ(p.return_index, dual() && c >= 16 ? 1 : 0) << blk << " " << c;
      EXPECT_EQ(p.ring, laser < 8 ? laser : 23 - laser);
    }
  }
}

// Random channel bytes and azimuths inside valid framing: every point finite, in the range window,
// on a known ring, timed inside the packet's sweep.
TEST_P(MsopDecoderByReturnMode, HostileContentNeverGivesBadPoints) {
  std::mt19937_64 rng(20260512);
  const MsopDecoder d = make_decoder(GetParam());
  std::size_t accepted = 0, points = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    auto b = test::make_msop(0, 40, 0, 1);
    for (std::size_t i = 20; i < 1242; ++i) b[i] = static_cast<std::uint8_t>(rng());
    for (int k = 0; k < 12; ++k) {
      b[42 + 100 * static_cast<std::size_t>(k)] = 0xFF;
      b[43 + 100 * static_cast<std::size_t>(k)] = 0xEE;
      // Half the packets: sorted azimuths (plausible sweep); the others fully random.
      const unsigned az = iter % 2 ? static_cast<unsigned>(rng() % 36000)
                                   : static_cast<unsigned>((rng() % 200) + 2500 * static_cast<unsigned>(k));
      test::set_block_azimuth(b, k, az);
    }
    test::put_time(b, 20, {2026, 5, 12, 9, 30, 0, static_cast<int>(rng() % 1000), static_cast<int>(rng() % 1000)});
    Decoded r = run(d, b);
    if (!r.check.ok()) {
      EXPECT_TRUE(r.check.status == MsopStatus::kAzimuthSweep) << describe(r.check);
      continue;
    }
    ++accepted;
    for (const LidarPoint& p : r.points) {
      ++points;
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
      const double range = std::hypot(static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z));
      ASSERT_LE(range, 150.0 + kRx + 1e-3);
      ASSERT_GE(range, 0.4 - kRx - 1e-3);
      ASSERT_LE(std::abs(p.z), 150.0 * std::sin(15.01 * kDeg) + 1e-3);
      ASSERT_LT(p.ring, 16);
      ASSERT_LE(p.return_index, dual() ? 1 : 0);
      ASSERT_GE(p.dt_ns, 0);
      ASSERT_LT(p.dt_ns, 100'000'000);  // a packet sweeps less than a turn (100 ms at 600 rpm)
      ASSERT_GE(p.intensity, 0.0f);
      ASSERT_LE(p.intensity, 255.0f);
    }
  }
  EXPECT_GE(accepted, 10000u);  // the sorted half; random azimuths nearly always sweep a turn
  EXPECT_GT(points, 1'000'000u);
}

std::string mode_name(const ::testing::TestParamInfo<config::ReturnMode>& mode) {
  return config::to_string(mode.param);
}
INSTANTIATE_TEST_SUITE_P(RigReturnModes, MsopDecoderByReturnMode,
                         ::testing::Values(config::ReturnMode::kStrongest, config::ReturnMode::kLast,
                                           config::ReturnMode::kDual),
                         mode_name);

// Fully random 1248-byte buffers (random framing too) are rejected or, if they pass, still sane.
TEST(MsopDecoder, RandomBuffers) {
  std::mt19937_64 rng(7);
  const MsopDecoder d = make_decoder();
  std::vector<std::uint8_t> b(1248);
  const std::vector<std::uint8_t> valid = test::make_msop(0, 40, 0, 1);
  int accepted = 0;
  for (int iter = 0; iter < 200000; ++iter) {
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    if (iter % 4 == 0) std::copy(valid.begin(), valid.begin() + 8, b.begin());  // right magic, random rest
    Decoded r = run(d, b);
    if (!r.check.ok()) {
      EXPECT_EQ(r.counts.points, 0u);
      continue;
    }
    ++accepted;
    for (const LidarPoint& p : r.points) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z));
  }
  EXPECT_EQ(accepted, 0);  // 12 block flags alone make a random pass a 2^-192 event
}

}  // namespace
}  // namespace armap::robosense
