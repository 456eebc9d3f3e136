// Simulated RS-16 packets against the real unit's (shared/data/real/rs16-washing-house, read in
// place: the file has no licence and is never copied): same lengths, magics, constant bytes,
// block flags, azimuth and time steps, packets per rotation, counters, tails, no-return code, and
// the same DIFOP layout and rate. Decoded here with a test-local reader (sensors.md §1.2, §1.5).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "armap/sim/sensors/rs16_simulator.hpp"
#include "sim_world_fixture.hpp"
#include "test_bytes.hpp"

namespace armap::sim {
namespace {

using test::be16;
using test::be24;
using test::be32;
using Packet = std::vector<std::uint8_t>;

const std::uint8_t kMsopMagic[8] = {0x55, 0xAA, 0x05, 0x0A, 0x5A, 0xA5, 0x50, 0xA0};
const std::uint8_t kDifopMagic[8] = {0xA5, 0xFF, 0x00, 0x5A, 0x11, 0x11, 0x55, 0x55};

bool has_magic(const Packet& p, const std::uint8_t* magic) {
  return p.size() >= 8 && std::equal(magic, magic + 8, p.begin());
}

// Microseconds of the day from an RSTimestampYMD (enough for steps inside one capture).
std::int64_t time_of_day_us(const std::uint8_t* t) {
  return ((t[3] * 60 + t[4]) * 60 + t[5]) * 1'000'000LL + be16(t + 6) * 1000LL + be16(t + 8);
}

struct Streams {
  std::vector<Packet> msop, difop;
};

struct Stats {
  std::map<int, int> block_step, header_step_us, packets_per_rotation;
  bool index_plus_one = true, flags_ok = true, tails_ok = true;
  std::size_t no_return = 0, zero_distance = 0, channels = 0;
  std::map<int, std::size_t> no_return_reflectivity;
};

Stats msop_stats(const std::vector<Packet>& msop) {
  Stats s;
  int since_wrap = -1;
  for (std::size_t i = 0; i < msop.size(); ++i) {
    const Packet& p = msop[i];
    for (int b = 0; b < 12; ++b) {
      const std::uint8_t* blk = &p[42 + 100 * b];
      s.flags_ok &= blk[0] == 0xFF && blk[1] == 0xEE;
      if (b < 11) ++s.block_step[(be16(blk + 102) - be16(blk + 2) + 36000) % 36000];
      for (int c = 0; c < 32; ++c) {
        const std::uint16_t d = be16(blk + 4 + 3 * c);
        s.no_return += d == 0xFFFF;
        if (d == 0xFFFF) ++s.no_return_reflectivity[blk[6 + 3 * c]];
        s.zero_distance += d == 0;
        ++s.channels;
      }
    }
    s.tails_ok &= p[1246] == 0x00 && p[1247] == 0xFF;
    if (i == 0) continue;
    const Packet& q = msop[i - 1];
    s.index_plus_one &= be32(&p[1242]) == be32(&q[1242]) + 1;
    ++s.header_step_us[static_cast<int>(time_of_day_us(&p[20]) - time_of_day_us(&q[20]))];
    if (be16(&p[44]) < be16(&q[44])) {  // azimuth wrapped: a rotation ended
      if (since_wrap >= 0) ++s.packets_per_rotation[since_wrap];
      since_wrap = 0;
    }
    if (since_wrap >= 0) ++since_wrap;
  }
  return s;
}

class Rs16RealCapture : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string path = test::shared_data_path("rs16-washing-house/rs16_washing_house.pcap");
    const auto file = path.empty() ? std::nullopt : test::read_file(path);
    if (!file) GTEST_SKIP() << "real RS-16 capture not found (set ARMAP_SHARED_DATA): " << path;
    for (auto& u : test::read_pcap_udp(*file)) {
      if (has_magic(u.payload, kMsopMagic))
        real_.msop.push_back(std::move(u.payload));
      else if (has_magic(u.payload, kDifopMagic))
        real_.difop.push_back(std::move(u.payload));
    }
    world_ = test::make_world("office", 30.0);
    if (!world_) GTEST_SKIP() << "office scene not found";
    Rs16SimConfig c = test::lidar_config(0);
    c.temperature_c = 69.3;  // the real unit's, so the temperature bytes can be compared as well
    Rs16Simulator sim(c, *world_->trajectory, *world_->caster, 3);
    sim.run(2.0, 6.0, test::kTestOrigin, [&](const LidarDatagram& d) {
      (d.is_difop ? sim_.difop : sim_.msop).emplace_back(d.payload.begin(), d.payload.end());
      send_us_.push_back(d.sent_tst_us);
    });
  }
  Streams real_, sim_;
  std::vector<TstUs> send_us_;
  std::unique_ptr<test::SimWorld> world_;
};

TEST_F(Rs16RealCapture, MsopHeadersAndConstants) {
  ASSERT_EQ(real_.msop.size(), 3000u);
  ASSERT_GT(sim_.msop.size(), 2900u);
  for (const auto* s : {&real_, &sim_}) {
    for (const Packet& p : s->msop) ASSERT_EQ(p.size(), 1248u);
  }
  const Packet& r = real_.msop.front();
  for (const Packet& p : sim_.msop) {
    for (int i = 8; i < 20; ++i) ASSERT_EQ(p[i], r[i]) << i;
    for (int i = 30; i < 42; ++i) ASSERT_EQ(p[i], r[i]) << "header byte " << i;  // type, reserved, temperatures
  }
  // Year, ms and us ranges are valid in both.
  for (const auto* s : {&real_, &sim_}) {
    for (const Packet& p : s->msop) {
      ASSERT_GE(p[21], 1);
      ASSERT_LE(p[21], 12);
      ASSERT_LT(be16(&p[26]), 1000);
      ASSERT_LT(be16(&p[28]), 1000);
    }
  }
}

TEST_F(Rs16RealCapture, MsopTimingAndCounters) {
  const Stats r = msop_stats(real_.msop), s = msop_stats(sim_.msop);
  for (const Stats* st : {&r, &s}) {
    EXPECT_TRUE(st->flags_ok);
    EXPECT_TRUE(st->tails_ok);
    EXPECT_TRUE(st->index_plus_one);
    EXPECT_EQ(st->zero_distance, 0u);
    EXPECT_GT(st->no_return, 0u) << "0xFFFF marks no return";
    // ... with a small noise-floor reflectivity, 1 the most common value.
    std::size_t small = 0, ones = 0;
    for (const auto& [v, n] : st->no_return_reflectivity) {
      if (v >= 1 && v <= 20) small += n;
      if (v == 1) ones = n;
    }
    EXPECT_GT(static_cast<double>(small), 0.99 * static_cast<double>(st->no_return));
    EXPECT_GT(static_cast<double>(ones), 0.4 * static_cast<double>(st->no_return));
    // Block-to-block azimuth step 0.40 deg (+-0.01 from rounding), mostly exactly 40.
    for (const auto& [step, n] : st->block_step) {
      EXPECT_GE(step, 39);
      EXPECT_LE(step, 41);
    }
    EXPECT_GT(st->block_step.at(40), st->block_step.count(39) ? st->block_step.at(39) : 0);
    // Header time steps 1333 / 1334 us.
    for (const auto& [step, n] : st->header_step_us) {
      EXPECT_TRUE(step == 1333 || step == 1334) << step;
    }
    // 75 packets per rotation.
    ASSERT_FALSE(st->packets_per_rotation.empty());
    for (const auto& [count, n] : st->packets_per_rotation) EXPECT_EQ(count, 75);
  }
  // Same share of 1333 vs 1334 (a third of the steps are 1334 at 1333.33 us; the real unit 1333.25).
  const double real_1334 = static_cast<double>(r.header_step_us.at(1334)) / static_cast<double>(real_.msop.size());
  const double sim_1334 = static_cast<double>(s.header_step_us.at(1334)) / static_cast<double>(sim_.msop.size());
  EXPECT_NEAR(sim_1334, real_1334, 0.1);
}

TEST_F(Rs16RealCapture, DifopLayoutAndRate) {
  ASSERT_EQ(real_.difop.size(), 40u);
  ASSERT_EQ(sim_.difop.size(), 40u);
  const double real_angles[16] = {-15.0094, -13.0038, -10.9997, -9.0030, -7.0016, -5.0006, -2.9874, -1.0026,
                                  14.9994,  13.0038,  10.9997,  9.0030,  6.9980,  5.0006,  2.9946,  1.0026};
  const Rs16SimConfig c = test::lidar_config(0);
  auto angle = [](const Packet& p, int i) {
    const double m = be24(&p[1165 + 3 * i]) * 0.0001;
    return i < 8 ? -m : m;
  };
  const Packet& r = real_.difop.front();
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(angle(r, i), real_angles[i], 1e-9) << i;
    EXPECT_NEAR(angle(sim_.difop.front(), i), c.vertical_angles_deg[i], 1e-9) << i;
  }
  // Ports at 24/26/28/30: real (2244, 2244, 7788, 7788), ours per rig.md.
  EXPECT_EQ(be16(&r[24]), 2244);
  EXPECT_EQ(be16(&r[26]), 2244);
  EXPECT_EQ(be16(&r[28]), 7788);
  EXPECT_EQ(be16(&r[30]), 7788);
  const Packet& s = sim_.difop.front();
  EXPECT_EQ(be16(&s[24]), 6699);
  EXPECT_EQ(be16(&s[26]), 6699);
  EXPECT_EQ(be16(&s[28]), 7788);
  EXPECT_EQ(be16(&s[30]), 7788);
  EXPECT_EQ(be16(&s[8]), be16(&r[8]));    // rpm 600
  EXPECT_EQ(be16(&s[373]) / 6.0, 600.0);  // real-time rpm
  EXPECT_NEAR(be16(&r[373]) / 6.0, 600.0, 1.0);
  EXPECT_EQ(s[300], r[300]);  // single return
  EXPECT_EQ(s[357], 0x07);    // synced (the real one was not: 0)
  // Every other byte is what the real unit sends: differences only in fields we set or in
  // readings that vary on the real unit itself.
  std::set<int> varies_on_real_unit;
  for (int i = 0; i < 1248; ++i) {
    for (const Packet& p : real_.difop)
      if (p[i] != r[i]) varies_on_real_unit.insert(i);
  }
  auto in = [](int i, int begin, int end) { return i >= begin && i < end; };
  for (int i = 0; i < 1248; ++i) {
    if (s[i] == r[i] || varies_on_real_unit.count(i)) continue;
    const bool field = in(i, 10, 32) /*ip, mac, ports*/ || in(i, 45, 50) /*bottom fw*/ || in(i, 292, 298) /*sn*/ ||
                       in(i, 303, 313) /*time*/ || i == 357 /*gps*/ || in(i, 362, 366) /*temperatures*/ ||
                       in(i, 373, 375) /*rpm*/ || in(i, 382, 468) /*gprmc*/ || in(i, 1165, 1213) /*angles*/;
    EXPECT_TRUE(field) << "DIFOP byte " << i << " differs from the real unit";
  }
  // One DIFOP every 100 ms: the real UTC ms field steps by 100; ours too, and so do send times.
  for (const auto* st : {&real_, &sim_}) {
    for (std::size_t k = 1; k < st->difop.size(); ++k) {
      const std::int64_t dt = time_of_day_us(&st->difop[k][303]) - time_of_day_us(&st->difop[k - 1][303]);
      EXPECT_NEAR(static_cast<double>(dt), 100'000.0, st == &real_ ? 1000.0 : 0.0) << k;
    }
  }
  // GPRMC: the time server's sentence of the DIFOP's own second.
  const std::string gprmc(reinterpret_cast<const char*>(&s[382]));
  EXPECT_EQ(gprmc.rfind("$GPRMC,", 0), 0u);
  const std::string hhmmss = gprmc.substr(7, 6);
  char expect[16];
  std::snprintf(expect, sizeof expect, "%02d%02d%02d", s[306], s[307], s[308]);
  EXPECT_EQ(hhmmss, expect);
}

}  // namespace
}  // namespace armap::sim
