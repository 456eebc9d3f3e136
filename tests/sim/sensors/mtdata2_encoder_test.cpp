// MTData2 payload and Xbus framing, checked with the test-local framer and against real Xsens
// captures (shared/data/real/xsens-mtig710-einride, MIT).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "armap/sim/sensors/mtdata2_encoder.hpp"
#include "armap/sim/sensors/mti3_simulator.hpp"
#include "test_xbus.hpp"

namespace armap::sim {
namespace {

using test::be16;
using test::be32;
using test::bef32;

TEST(Xbus, KnownFrames) {
  // sensors.md §2.1 worked examples.
  EXPECT_EQ(xbus_frame(0x30, {}), (std::vector<std::uint8_t>{0xFA, 0xFF, 0x30, 0x00, 0xD1}));
  EXPECT_EQ(xbus_frame(0x10, {}), (std::vector<std::uint8_t>{0xFA, 0xFF, 0x10, 0x00, 0xF1}));
  EXPECT_EQ(xbus_frame(0x00, {}), (std::vector<std::uint8_t>{0xFA, 0xFF, 0x00, 0x00, 0x01}));
  const std::vector<std::uint8_t> big(300, 0xAB);
  const auto f = xbus_frame(0x36, big);
  ASSERT_EQ(f.size(), 300u + 7u);
  EXPECT_EQ(f[3], 0xFF);
  EXPECT_EQ(be16(&f[4]), 300);
  const auto framed = test::frame_xbus(f);
  ASSERT_EQ(framed.messages.size(), 1u);
  EXPECT_TRUE(framed.messages[0].checksum_ok);
  EXPECT_EQ(framed.messages[0].payload, big);
}

Mti3Sample example() {
  Mti3Sample s;
  s.packet_counter = 0xFFFE;
  s.sample_time_fine = 0xFFFFFF9C;
  s.quaternion_wxyz = {0.9f, 0.1f, -0.2f, 0.3f};
  s.acceleration_m_s2 = {-0.017374228686094284f, -7.255744934082031f, -1.209552526473999f};
  s.rate_of_turn_rad_s = {-0.002965700812637806f, 0.0022035164292901754f, 0.0017225710907950997f};
  s.status_word = kStatusSelfTestOk | kStatusOrientationValid | kStatusSyncInMarker;
  return s;
}

TEST(MtData2, PacketsInOrderWithValues) {
  const Mti3Sample s = example();
  const auto payload = encode_mtdata2_payload(s);
  EXPECT_EQ(payload.size(), 68u);
  const auto msg = xbus_frame(kXbusMidMtData2, payload);
  EXPECT_EQ(msg.size(), 73u);
  const auto framed = test::frame_xbus(msg);
  ASSERT_EQ(framed.messages.size(), 1u);
  ASSERT_TRUE(framed.messages[0].checksum_ok);
  EXPECT_EQ(framed.messages[0].mid, 0x36);
  std::vector<test::MtData2Packet> p;
  ASSERT_TRUE(test::parse_mtdata2(framed.messages[0].payload, p));
  ASSERT_EQ(p.size(), 6u);
  const std::uint16_t ids[6] = {0x1020, 0x1060, 0x2010, 0x4020, 0x8020, 0xE020};
  const std::uint8_t sizes[6] = {2, 4, 16, 12, 12, 4};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(p[i].data_id, ids[i]);
    EXPECT_EQ(p[i].size, sizes[i]);
  }
  EXPECT_EQ(be16(p[0].data), 0xFFFE);
  EXPECT_EQ(be32(p[1].data), 0xFFFFFF9Cu);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(bef32(p[2].data + 4 * k), s.quaternion_wxyz[k]);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(bef32(p[3].data + 4 * k), s.acceleration_m_s2[k]);
    EXPECT_EQ(bef32(p[4].data + 4 * k), s.rate_of_turn_rad_s[k]);
  }
  EXPECT_EQ(be32(p[5].data), (1u << 0) | (1u << 1) | (1u << 21));
}

// The real stream's float32 packets have the same DataID/size layout as ours, and our encoder
// reproduces the real bytes for the real values.
TEST(MtData2, LayoutMatchesRealXsensStream) {
  const std::string path = test::shared_data_path("xsens-mtig710-einride/1/output.bin");
  const auto file = path.empty() ? std::nullopt : test::read_file(path);
  if (!file) GTEST_SKIP() << "real Xsens data not found (set ARMAP_SHARED_DATA): " << path;
  const auto framed = test::frame_xbus(*file);
  ASSERT_EQ(framed.messages.size(), 100u);
  EXPECT_EQ(framed.skipped_bytes, 0u);
  std::map<std::uint16_t, std::uint8_t> sizes;
  std::uint16_t last_counter = 0;
  bool first = true;
  for (const auto& m : framed.messages) {
    ASSERT_TRUE(m.checksum_ok);
    ASSERT_EQ(m.mid, 0x36);
    std::vector<test::MtData2Packet> p;
    ASSERT_TRUE(test::parse_mtdata2(m.payload, p));
    for (const auto& pk : p) {
      sizes[pk.data_id] = pk.size;
      if (pk.data_id == 0x1020) {
        const std::uint16_t c = be16(pk.data);
        if (!first) {
          EXPECT_EQ(c, static_cast<std::uint16_t>(last_counter + 1));
        }
        last_counter = c;
        first = false;
      }
    }
  }
  EXPECT_EQ(sizes.at(0x1020), 2);
  EXPECT_EQ(sizes.at(0x1060), 4);
  EXPECT_EQ(sizes.at(0x4020), 12);
  EXPECT_EQ(sizes.at(0x8020), 12);
  EXPECT_EQ(sizes.at(0xE020), 4);

  // First real message (golden: PacketCounter 43398, SampleTimeFine 51703123, Acceleration and
  // RateOfTurn as in example()): our packets for those values are byte-identical to the real ones.
  std::vector<test::MtData2Packet> real;
  ASSERT_TRUE(test::parse_mtdata2(framed.messages[0].payload, real));
  Mti3Sample s = example();
  s.packet_counter = 43398;
  s.sample_time_fine = 51703123;
  const auto ours = encode_mtdata2_payload(s);
  std::vector<test::MtData2Packet> mine;
  ASSERT_TRUE(test::parse_mtdata2(ours, mine));
  auto bytes_of = [](const std::vector<test::MtData2Packet>& v, std::uint16_t id) {
    for (const auto& pk : v)
      if (pk.data_id == id) return std::vector<std::uint8_t>(pk.data - 3, pk.data + pk.size);
    return std::vector<std::uint8_t>{};
  };
  for (std::uint16_t id : {0x1020, 0x1060, 0x4020, 0x8020}) {
    EXPECT_FALSE(bytes_of(real, id).empty()) << std::hex << id;
    EXPECT_EQ(bytes_of(real, id), bytes_of(mine, id)) << std::hex << id;
  }
  // Quaternion (w x y z float32) layout as in the real set 5.
  const std::string path5 = test::shared_data_path("xsens-mtig710-einride/5/output.bin");
  if (const auto f5 = test::read_file(path5)) {
    const auto m5 = test::frame_xbus(*f5);
    ASSERT_FALSE(m5.messages.empty());
    bool found = false;
    for (const auto& m : m5.messages) {
      std::vector<test::MtData2Packet> p;
      ASSERT_TRUE(test::parse_mtdata2(m.payload, p));
      for (const auto& pk : p) {
        if (pk.data_id != 0x2010) continue;
        found = true;
        EXPECT_EQ(pk.size, 16);
        double n = 0;
        for (int k = 0; k < 4; ++k) n += std::pow(static_cast<double>(bef32(pk.data + 4 * k)), 2);
        EXPECT_NEAR(n, 1.0, 1e-5);
      }
    }
    EXPECT_TRUE(found);
  }
}

}  // namespace
}  // namespace armap::sim
