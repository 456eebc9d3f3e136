// MSOP validation: every rejection path, and the header fields of a valid packet.
#include "armap/robosense/msop_packet.hpp"

#include <gtest/gtest.h>

#include "armap/robosense/rs_timestamp.hpp"
#include "rs16_test_packets.hpp"

namespace armap::robosense {
namespace {

using test::make_msop;

MsopCheck check(const std::vector<std::uint8_t>& b) {
  MsopHeader h;
  return parse_msop_header(b, h);
}

TEST(MsopPacket, ValidPacketHeaderFields) {
  test::TestTime t{2026, 5, 12, 9, 30, 15, 123, 456};
  auto b = make_msop(100, 40, 2000, 0xDEADBEEF, t);
  MsopHeader h;
  ASSERT_TRUE(parse_msop_header(b, h).ok());
  // 2026-05-12T09:30:15.123456Z, from `date -u -d 2026-05-12T09:30:15Z +%s` = 1778578215.
  EXPECT_EQ(h.tst_us, 1778578215LL * 1'000'000 + 123456);
  EXPECT_EQ(h.year, 2026);
  EXPECT_EQ(h.sequence, 0xDEADBEEFu);
  EXPECT_NEAR(h.temperature_c, 69.3125, 1e-12);  // A8 22 -> (34 << 5 | 21) * 0.0625
  EXPECT_EQ(h.azimuth_cdeg[0], 100);
  EXPECT_EQ(h.azimuth_cdeg[11], 540);
}

TEST(MsopPacket, NegativeTemperature) {
  const std::uint8_t bytes[2] = {0x08, 0x80};  // low5 = 1, sign set, high7 = 0
  EXPECT_DOUBLE_EQ(parse_rs_temperature_c(bytes), -0.0625);
}

TEST(MsopPacket, Lengths) {
  auto b = make_msop(0, 40, 100, 1);
  for (std::size_t n : {0u, 1u, 42u, 512u, 1247u, 1249u, 1290u}) {
    std::vector<std::uint8_t> c(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(n, 1248)));
    c.resize(n, 0);
    const MsopCheck r = check(c);
    EXPECT_EQ(r.status, MsopStatus::kWrongLength) << n;
    EXPECT_EQ(r.detail, static_cast<int>(n));
    EXPECT_NE(describe(r).find(std::to_string(n) + "-byte payload"), std::string::npos);
  }
  std::vector<std::uint8_t> velodyne(1206, 0xFF);
  const MsopCheck v = check(velodyne);
  EXPECT_EQ(v.status, MsopStatus::kVelodynePacket);
  EXPECT_EQ(describe(v), "1206-byte payload: a Velodyne VLP-16 packet, not RS-16 MSOP (1248 bytes)");
}

TEST(MsopPacket, Magics) {
  auto b = make_msop(0, 40, 100, 1);
  auto helios = b;
  helios[3] = 0x5A;  // 55 AA 05 5A
  EXPECT_EQ(check(helios).status, MsopStatus::kHeliosMagic);
  EXPECT_NE(describe(check(helios)).find("Helios MSOP magic: not an RS-16"), std::string::npos);
  auto difop = test::make_difop();
  EXPECT_EQ(check(difop).status, MsopStatus::kDifopOnMsopPort);
  for (std::size_t i = 0; i < 8; ++i) {
    auto c = b;
    c[i] ^= 0x01;
    const MsopStatus s = check(c).status;
    EXPECT_TRUE(s == MsopStatus::kWrongMagic || s == MsopStatus::kHeliosMagic) << i;
    if (i >= 4) {
      EXPECT_EQ(s, MsopStatus::kWrongMagic) << i;
    }
  }
}

TEST(MsopPacket, BlockFlagsNamesTheBlock) {
  for (int blk : {0, 5, 11}) {
    for (int byte : {0, 1}) {
      auto b = make_msop(0, 40, 100, 1);
      b[42 + 100 * static_cast<std::size_t>(blk) + static_cast<std::size_t>(byte)] = 0x00;
      const MsopCheck r = check(b);
      EXPECT_EQ(r.status, MsopStatus::kBadBlockFlag);
      EXPECT_EQ(r.detail, blk);
      EXPECT_EQ(describe(r), "block " + std::to_string(blk) + " does not start with FF EE");
    }
  }
}

TEST(MsopPacket, Azimuths) {
  auto b = make_msop(0, 40, 100, 1);
  test::set_block_azimuth(b, 7, 36000);
  EXPECT_EQ(check(b).status, MsopStatus::kBadAzimuth);
  EXPECT_EQ(check(b).detail, 7);
  test::set_block_azimuth(b, 7, 0xFFFF);
  EXPECT_EQ(check(b).status, MsopStatus::kBadAzimuth);
  // Wrapping across 0 is normal ...
  EXPECT_TRUE(check(make_msop(35900, 40, 100, 1)).ok());
  // ... a blind-zone jump within a packet too (sweep < one turn) ...
  auto blind = make_msop(100, 40, 100, 1);
  for (int k = 6; k < 12; ++k) test::set_block_azimuth(blind, k, 20000 + 40 * static_cast<unsigned>(k));
  EXPECT_TRUE(check(blind).ok());
  // ... but azimuths that run backwards sweep (almost) a whole turn per step.
  auto backwards = make_msop(5000, 36000 - 40, 100, 1);
  EXPECT_EQ(check(backwards).status, MsopStatus::kAzimuthSweep);
}

TEST(MsopPacket, Tail) {
  auto b = make_msop(0, 40, 100, 1);
  b[1247] = 0xFE;
  EXPECT_EQ(check(b).status, MsopStatus::kBadTail);
  b = make_msop(0, 40, 100, 1);
  b[1246] = 0x01;
  EXPECT_EQ(check(b).status, MsopStatus::kBadTail);
}

TEST(MsopPacket, HeaderTime) {
  const test::TestTime bad[] = {{2026, 0, 1},
                                {2026, 13, 1},
                                {2026, 4, 31},
                                {2025, 2, 29},
                                {2026, 1, 1, 24},
                                {2026, 1, 1, 0, 60},
                                {2026, 1, 1, 0, 0, 60},
                                {2026, 1, 1, 0, 0, 0, 1000},
                                {2026, 1, 1, 0, 0, 0, 0, 1000}};
  for (const auto& t : bad) {
    EXPECT_EQ(check(make_msop(0, 40, 100, 1, t)).status, MsopStatus::kBadHeaderTime)
        << t.year << "-" << t.month << "-" << t.day << " " << t.hour << ":" << t.minute << ":" << t.second << "."
        << t.ms << "." << t.us;
  }
  EXPECT_TRUE(check(make_msop(0, 40, 100, 1, {2024, 2, 29, 23, 59, 59, 999, 999})).ok());
  // The free-running clock's date is a valid date (the clock state says what it means).
  MsopHeader h;
  ASSERT_TRUE(parse_msop_header(make_msop(0, 40, 100, 1, {2017, 1, 1, 0, 3, 19}), h).ok());
  EXPECT_EQ(h.year, 2017);
  EXPECT_EQ(h.tst_us, (1483228800LL + 199) * 1'000'000);  // 2017-01-01T00:00:00Z = 1483228800
}

TEST(MsopPacket, EveryStatusHasANameAndADescription) {
  for (int s = 0; s < kMsopStatusCount; ++s) {
    const MsopCheck c{static_cast<MsopStatus>(s), 3};
    EXPECT_STRNE(to_string(c.status), "unknown");
    EXPECT_NE(describe(c), "unknown MSOP status");
  }
}

}  // namespace
}  // namespace armap::robosense
