// Scan assembly on synthetic packet streams from a virtual rotor (600 rpm: 40 per block, 75
// packets per turn): cuts, stamps, completeness, loss attribution, breaks, buffer recycling.
#include "armap/robosense/scan_assembler.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "armap/robosense/rs16_stream.hpp"
#include "rs16_test_packets.hpp"

namespace armap::robosense {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Rotor {
  unsigned az_cdeg = 0;                        // first block of the next packet
  std::int64_t t_us = 1778578200LL * 1000000;  // 2026-05-12T09:30:00Z
  std::uint32_t seq = 1;

  std::vector<std::uint8_t> next() {
    const std::int64_t s = t_us / 1000000, us = t_us % 1000000;
    test::TestTime tt{2026,
                      5,
                      12,
                      9,
                      static_cast<int>(30 + (s - 1778578200) / 60),
                      static_cast<int>((s - 1778578200) % 60),
                      static_cast<int>(us / 1000),
                      static_cast<int>(us % 1000)};
    auto b = test::make_msop(az_cdeg, 40, 2000, seq, tt);
    az_cdeg = (az_cdeg + 12 * 40) % 36000;
    t_us += 1332;  // 24 x 55.5 us
    ++seq;
    return b;
  }
  void skip(int packets) {
    for (int i = 0; i < packets; ++i) next();
  }
};

MsopDecoder decoder(std::uint8_t lidar_id = 0) {
  std::array<double, 16> a{};
  for (std::size_t i = 0; i < 16; ++i) a[i] = (static_cast<double>(i) - 7.5) * 2 * kDeg;
  MsopDecoderConfig config;
  config.lidar_id = lidar_id;  // the points' id; Rs16Stream gives decoder and assembler the same
  return MsopDecoder(config, make_calibration(a, 0.005, AngleSource::kDifop));
}

struct Collected {
  std::vector<Scan> scans;
  std::vector<ScanInfo> infos;
};

void drain(ScanAssembler& a, Collected& c) {
  Scan s;
  ScanInfo i;
  while (a.take(s, &i)) {
    c.scans.push_back(s);
    c.infos.push_back(i);
  }
}

void push(ScanAssembler& a, const MsopDecoder& d, const std::vector<std::uint8_t>& bytes, Collected& c,
          PacketContext ctx = {}) {
  MsopPacket p;
  ASSERT_TRUE(d.inspect(bytes, p).ok());
  a.push(d, p, ctx);
  drain(a, c);
}

TEST(ScanAssembler, CutsWholeRotationsAndStampsTheFirstFiring) {
  const MsopDecoder d = decoder(2);
  ScanAssembler a(ScanAssemblerConfig{2, 90.0 * kDeg, 600});
  EXPECT_EQ(a.cut_azimuth_cdeg(), 9000);
  Rotor r;
  r.az_cdeg = 20000;  // starts mid-rotation
  Collected c;
  for (int i = 0; i < 75 * 4 + 10; ++i) push(a, d, r.next(), c);  // 52 + 3 x 75 + 33
  a.finish();
  drain(a, c);
  ASSERT_EQ(c.scans.size(), 5u);  // partial, 3 whole, partial
  EXPECT_FALSE(c.scans[0].complete);
  EXPECT_FALSE(c.infos[0].started_at_cut);
  for (int k = 1; k <= 3; ++k) {
    const Scan& s = c.scans[static_cast<std::size_t>(k)];
    EXPECT_TRUE(s.complete) << k;
    EXPECT_EQ(c.infos[static_cast<std::size_t>(k)].blocks, 900u);
    EXPECT_EQ(c.infos[static_cast<std::size_t>(k)].first_azimuth_cdeg, 9000);
    EXPECT_EQ(c.infos[static_cast<std::size_t>(k)].last_azimuth_cdeg, 8960);
    EXPECT_EQ(s.points.size(), 900u * 32u);
    EXPECT_EQ(s.lidar_id, 2);
    EXPECT_EQ(s.points.front().dt_ns, 0);  // stamp = first firing of the first block
    EXPECT_EQ(s.points.front().lidar_id, 2);
    for (const LidarPoint& p : s.points) ASSERT_GE(p.dt_ns, 0);
    // 900 blocks of 111 us = 99.9 ms; 75 packets of 1332 us.
    EXPECT_EQ(s.points.back().dt_ns, 899 * 111000 + 55500 + 15 * 2800);
    if (k > 1) {
      EXPECT_EQ(s.stamp_tst_us - c.scans[static_cast<std::size_t>(k - 1)].stamp_tst_us, 75 * 1332);
    }
  }
  EXPECT_FALSE(c.scans[4].complete);
  EXPECT_TRUE(c.infos[4].started_at_cut);
  EXPECT_FALSE(c.infos[4].ended_at_cut);
}

TEST(ScanAssembler, CutInsideAPacketSplitsIt) {
  const MsopDecoder d = decoder();
  ScanAssembler a(ScanAssemblerConfig{0, 10.0 * kDeg, 600});  // 1000: between blocks at 960 and 1000
  Rotor r;
  r.az_cdeg = 760;  // packet 0 blocks: 760..1200; cut at block 6 (1000)
  Collected c;
  push(a, d, r.next(), c);
  for (int i = 0; i < 75; ++i) push(a, d, r.next(), c);
  ASSERT_EQ(c.scans.size(), 2u);
  EXPECT_EQ(c.infos[0].blocks, 6u);  // 760..960: a tail of the previous rotation
  EXPECT_FALSE(c.scans[0].complete);
  EXPECT_TRUE(c.infos[0].ended_at_cut);
  EXPECT_TRUE(c.scans[1].complete);
  EXPECT_EQ(c.infos[1].blocks, 900u);
  EXPECT_EQ(c.scans[1].packets, 76u);  // 6 blocks of the first packet, 74 whole, 6 of the last
  // Stamp = block 6 of the first packet = header + 6 x 111 us.
  EXPECT_EQ(c.scans[1].stamp_tst_us, 1778578200LL * 1000000 + 666);
}

TEST(ScanAssembler, StartJustAfterTheCutIsWhole) {
  const MsopDecoder d = decoder();
  ScanAssembler a(ScanAssemblerConfig{0, 0.0, 600});
  Rotor r;
  r.az_cdeg = 30;  // < 1.5 blocks after the cut: nothing of this rotation was missed
  Collected c;
  for (int i = 0; i < 75; ++i) push(a, d, r.next(), c);
  a.finish();  // ends at 35990: < 1.5 blocks before the cut
  drain(a, c);
  ASSERT_EQ(c.scans.size(), 1u);
  EXPECT_TRUE(c.scans[0].complete);
  EXPECT_TRUE(c.infos[0].started_at_cut);
  EXPECT_TRUE(c.infos[0].ended_at_cut);
  EXPECT_FALSE(c.infos[0].ended_by_break);
}

TEST(ScanAssembler, LossInsideARotationIsCountedAndFlagged) {
  const MsopDecoder d = decoder();
  ScanAssembler a(ScanAssemblerConfig{0, 0.0, 600});
  Rotor r;
  Collected c;
  for (int i = 0; i < 75; ++i) push(a, d, r.next(), c);  // rotation 0 complete... closed at next cut
  for (int i = 0; i < 20; ++i) push(a, d, r.next(), c);
  r.skip(3);
  push(a, d, r.next(), c, PacketContext{3, false, false});
  for (int i = 0; i < 51 + 1; ++i) push(a, d, r.next(), c);
  ASSERT_EQ(c.scans.size(), 2u);
  EXPECT_TRUE(c.scans[0].complete);
  EXPECT_FALSE(c.scans[1].complete);
  EXPECT_EQ(c.scans[1].lost_packets, 3u);
  EXPECT_TRUE(c.infos[1].started_at_cut);
  EXPECT_TRUE(c.infos[1].ended_at_cut);
  EXPECT_EQ(c.infos[1].blocks, 900u - 36u);
}

TEST(ScanAssembler, LossAcrossTheCutGoesToTheSideThatIsNotWhole) {
  const MsopDecoder d = decoder();
  ScanAssembler a(ScanAssemblerConfig{0, 0.0, 600});
  Rotor r;
  Collected c;
  for (int i = 0; i < 75; ++i) push(a, d, r.next(), c);  // 0..35960
  r.skip(2);                                             // packets at 0 and 480 lost
  push(a, d, r.next(), c, PacketContext{2, false, false});
  ASSERT_EQ(c.scans.size(), 1u);
  EXPECT_TRUE(c.scans[0].complete);  // ended 0.4 deg before the cut: whole
  EXPECT_EQ(c.scans[0].lost_packets, 0u);
  for (int i = 0; i < 75; ++i) push(a, d, r.next(), c);
  ASSERT_EQ(c.scans.size(), 2u);
  EXPECT_FALSE(c.scans[1].complete);
  EXPECT_FALSE(c.infos[1].started_at_cut);
  EXPECT_EQ(c.scans[1].lost_packets, 2u);
}

TEST(ScanAssembler, BreaksCloseTheScanAndNeverMerge) {
  const MsopDecoder d = decoder();
  Rotor r;
  // A counter reset, time going backwards, and a gap of more than half a turn.
  for (int kind = 0; kind < 3; ++kind) {
    ScanAssembler a(ScanAssemblerConfig{0, 0.0, 600});
    Collected c;
    r = Rotor{};
    for (int i = 0; i < 30; ++i) push(a, d, r.next(), c);
    PacketContext ctx;
    if (kind == 0) ctx.break_before = true;
    if (kind == 1) r.t_us -= 10 * 1332;
    if (kind == 2) r.t_us += 60'000;
    push(a, d, r.next(), c, ctx);
    ASSERT_EQ(c.scans.size(), 1u) << kind;
    EXPECT_TRUE(c.infos[0].ended_by_break) << kind;
    EXPECT_FALSE(c.scans[0].complete) << kind;
    EXPECT_EQ(c.infos[0].blocks, 360u) << kind;
  }
}

TEST(ScanAssembler, NoCutForTooLongIsABreak) {
  const MsopDecoder d = decoder();
  ScanAssembler a(ScanAssemblerConfig{0, 0.0, 600});
  Collected c;
  // A rotor stuck at one azimuth: never crosses the cut; after 1.5 turns' time the scan is closed.
  std::int64_t t = 1778578200LL * 1000000;
  for (int i = 0; i < 120; ++i) {
    test::TestTime tt{2026, 5, 12, 9, 30, 0, static_cast<int>((t % 1000000) / 1000), static_cast<int>(t % 1000)};
    auto b = test::make_msop(5000, 0, 2000, static_cast<std::uint32_t>(i + 1), tt);
    push(a, d, b, c);
    t += 1332;
  }
  ASSERT_EQ(c.scans.size(), 1u);
  EXPECT_TRUE(c.infos[0].ended_by_break);
  EXPECT_LE(c.scans[0].points.back().dt_ns, 151'400'000);
}

TEST(ScanAssembler, DroppedWhenNotTaken) {
  const MsopDecoder d = decoder();
  ScanAssembler a(ScanAssemblerConfig{0, 0.0, 600});
  Rotor r;
  for (int i = 0; i < 75 * 7; ++i) {
    // The packet views the bytes: they must outlive it (ASan found a temporary here).
    const std::vector<std::uint8_t> bytes = r.next();
    MsopPacket p;
    ASSERT_TRUE(d.inspect(bytes, p).ok());
    a.push(d, p, {});
  }
  EXPECT_EQ(a.ready(), ScanAssembler::kMaxReady);
  EXPECT_EQ(a.dropped_scans(), 2u);
}

}  // namespace
}  // namespace armap::robosense
