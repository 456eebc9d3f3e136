// simulate_time_server against rig.md's CAN table: ids, payloads, rates, ordering, bus timing,
// camera exchange, seeded loss, and a timeline that survives a lost PPS.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "armap/sim/sensors/can_bit_timing.hpp"
#include "armap/sim/sensors/time_server_simulator.hpp"
#include "test_bytes.hpp"

namespace armap::sim {
namespace {

using test::le32;
using test::le64;

constexpr TstUs kStart = 1'778'578'200'000'000;  // a whole second

TEST(CanBitTiming, StuffBitsWithinBounds) {
  const std::uint8_t zeros[8] = {};
  const std::uint8_t alternating[8] = {0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55};
  const int z = can_stuff_bits(0x080, 8, zeros), a = can_stuff_bits(0x080, 8, alternating);
  EXPECT_GT(z, a);
  EXPECT_GE(z, 12);  // 64 zero bits alone force 64 / 4 - 1 = 15 stuff bits or so
  EXPECT_LE(z, 24);
  EXPECT_EQ(can_frame_bits(0x080, 8, alternating), 47 + 64 + a);
  // 2-byte trigger frame: 63 bits + stuffing.
  const std::uint8_t trig[2] = {0x03, 0x0F};
  EXPECT_GE(can_frame_bits(0x090, 2, trig), 63);
}

TEST(TimeServer, FramesPerRigMd) {
  TimeServerSimConfig c;
  c.frame_loss_probability = 0.0;
  c.pulse_seq_at_start = 4294967290u;  // wraps inside the run
  const TimeServerOutput out = simulate_time_server(c, kStart, kStart + 10 * kUsPerSecond, {}, 1);
  ASSERT_EQ(out.imu_pulse_tst_us.size(), 1000u);
  int pps = 0, pulses = 0, status = 0;
  TstUs last_pps = -1, last_end = 0;
  std::uint32_t last_seq = 0, last_uptime = 0;
  for (std::size_t i = 0; i < out.frames.size(); ++i) {
    const CanWireFrame& f = out.frames[i];
    EXPECT_EQ(f.dlc, 8);
    EXPECT_FALSE(f.host_to_ts);
    // Bus order and frame duration: a frame ends at least its own length after the previous.
    if (i > 0) {
      EXPECT_GE(f.tst_us - last_end, can_frame_bits(f.id, f.dlc, f.data.data()) * 2) << i;
    }
    last_end = f.tst_us;
    if (f.id == 0x080) {
      const TstUs edge = static_cast<TstUs>(le64(f.data.data()));
      EXPECT_EQ(edge % kUsPerSecond, 0);
      if (last_pps >= 0) {
        EXPECT_EQ(edge - last_pps, kUsPerSecond);
      }
      EXPECT_GT(f.tst_us, edge);
      EXPECT_LT(f.tst_us, edge + 300) << "PPS goes out first, right at the edge";
      last_pps = edge;
      ++pps;
    } else if (f.id == 0x081) {
      ASSERT_GE(last_pps, 0) << "a pulse before the first PPS of the run";
      const std::uint32_t seq = le32(f.data.data()), us = le32(f.data.data() + 4);
      if (pulses > 0) {
        EXPECT_EQ(seq, static_cast<std::uint32_t>(last_seq + 1));
      }
      last_seq = seq;
      EXPECT_EQ(us % 10000, 0u);
      EXPECT_LT(us, 1'000'000u);
      // Sent in the second of its own PPS (PPS first): last PPS + offset = the pulse edge.
      EXPECT_EQ(last_pps + us, out.imu_pulse_tst_us[static_cast<std::size_t>(pulses)]);
      ++pulses;
    } else if (f.id == 0x083) {
      EXPECT_EQ(f.data[0], 0x0D);  // GNSS locked | lidar PPS out | camera ready
      EXPECT_EQ(f.data[1], 12);
      EXPECT_EQ(f.data[2], 0);
      EXPECT_EQ(f.data[3], 0);
      const std::uint32_t up = le32(f.data.data() + 4);
      if (status > 0) {
        EXPECT_EQ(up, last_uptime + 1);
      } else {
        EXPECT_EQ(up, 600u);
      }
      last_uptime = up;
      ++status;
    } else {
      ADD_FAILURE() << "unexpected id " << f.id;
    }
  }
  EXPECT_EQ(pps, 10);
  EXPECT_EQ(status, 10);
  EXPECT_EQ(pulses, 1000);
  EXPECT_EQ(last_seq, static_cast<std::uint32_t>(4294967290u + 999));
  // Simultaneous frames at the edge: PPS, pulse 0, status in arbitration order.
  EXPECT_EQ(out.frames[0].id, 0x080);
  EXPECT_EQ(out.frames[1].id, 0x081);
  EXPECT_EQ(out.frames[2].id, 0x083);
  EXPECT_EQ(out.frames_lost, 0u);
}

TEST(TimeServer, WindowNotOnASecond) {
  TimeServerSimConfig c;
  c.frame_loss_probability = 0.0;
  const TimeServerOutput out = simulate_time_server(c, kStart + 123'456, kStart + 2 * kUsPerSecond, {}, 1);
  ASSERT_FALSE(out.imu_pulse_tst_us.empty());
  EXPECT_EQ(out.imu_pulse_tst_us.front(), kStart + 130'000);
  EXPECT_EQ(out.frames.front().id, 0x081);
  EXPECT_EQ(le32(out.frames.front().data.data() + 4), 130'000u);
}

TEST(TimeServer, CameraTriggerAndFired) {
  TimeServerSimConfig c;
  c.frame_loss_probability = 0.0;
  std::vector<CaptureRequest> req = {{1, kStart + 2'500'000, 0x0F},
                                     {2, kStart + 3'999'000, 0x0B},   // fires across a PPS edge
                                     {3, kStart + 5'000'000, 0x0F}};  // with the PPS burst
  const TimeServerOutput out = simulate_time_server(c, kStart, kStart + 8 * kUsPerSecond, req, 9);
  ASSERT_EQ(out.cam_fired_tst_us.size(), 3u);
  for (std::size_t k = 0; k < req.size(); ++k) {
    auto trig = std::find_if(out.frames.begin(), out.frames.end(),
                             [&](const CanWireFrame& f) { return f.id == 0x090 && f.data[0] == req[k].capture_id; });
    ASSERT_NE(trig, out.frames.end());
    EXPECT_TRUE(trig->host_to_ts);
    EXPECT_FALSE(trig->lost);
    EXPECT_EQ(trig->dlc, 2);
    EXPECT_EQ(trig->data[1], req[k].lens_mask);
    EXPECT_GE(trig->tst_us, req[k].trigger_tst_us);
    auto fired = std::find_if(trig, out.frames.end(),
                              [&](const CanWireFrame& f) { return f.id == 0x082 && f.data[0] == req[k].capture_id; });
    ASSERT_NE(fired, out.frames.end());
    EXPECT_EQ(fired->data[1], req[k].lens_mask);
    EXPECT_EQ(fired->data[2], 0);
    EXPECT_EQ(fired->data[3], 0);
    const TstUs fire = out.cam_fired_tst_us[k];
    EXPECT_GT(fire, trig->tst_us);
    EXPECT_LE(fire - trig->tst_us, 5000);
    EXPECT_EQ(le32(fired->data.data() + 4), static_cast<std::uint32_t>(fire % kUsPerSecond));
    EXPECT_GT(fired->tst_us, fire);
  }
  // The trigger due with the PPS burst loses arbitration to the time server's frames (0x090 > 0x08x).
  auto t3 = std::find_if(out.frames.begin(), out.frames.end(),
                         [](const CanWireFrame& f) { return f.id == 0x090 && f.data[0] == 3; });
  EXPECT_GT(t3->tst_us - (kStart + 5'000'000), 3 * 111 * 2);
}

TEST(TimeServer, LossIsSeededCountedAndWindowIndependent) {
  TimeServerSimConfig c;
  c.frame_loss_probability = 0.02;
  const TstUs end = kStart + 200 * kUsPerSecond;
  const TimeServerOutput a = simulate_time_server(c, kStart, end, {}, 5);
  const TimeServerOutput b = simulate_time_server(c, kStart, end, {}, 5);
  const TimeServerOutput other = simulate_time_server(c, kStart, end, {}, 6);
  std::uint64_t lost = 0;
  for (const auto& f : a.frames) lost += f.lost;
  EXPECT_EQ(lost, a.frames_lost);
  const double expected = 0.02 * static_cast<double>(a.frames.size());
  EXPECT_NEAR(static_cast<double>(lost), expected, 4 * std::sqrt(expected));
  ASSERT_EQ(a.frames.size(), b.frames.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(a.frames[i].lost, b.frames[i].lost);
    differs |= a.frames[i].lost != other.frames[i].lost;
  }
  EXPECT_TRUE(differs);
  // Two windows give the same frames as one (the orchestrator may simulate in pieces).
  TimeServerSimConfig c2 = c;
  c2.pulse_seq_at_start = 100 * 100;
  c2.uptime_at_start_s = c.uptime_at_start_s + 100;
  const TimeServerOutput first = simulate_time_server(c, kStart, kStart + 100 * kUsPerSecond, {}, 5);
  const TimeServerOutput second = simulate_time_server(c2, kStart + 100 * kUsPerSecond, end, {}, 5);
  ASSERT_EQ(first.frames.size() + second.frames.size(), a.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const CanWireFrame& x = i < first.frames.size() ? first.frames[i] : second.frames[i - first.frames.size()];
    EXPECT_EQ(x.tst_us, a.frames[i].tst_us);
    EXPECT_EQ(x.data, a.frames[i].data);
    EXPECT_EQ(x.lost, a.frames[i].lost);
  }
}

// What a daemon does: the pulse sequence numbers and offsets carry the timeline through a
// missing PPS. Reconstruct every received pulse's edge from the frames the host saw.
TEST(TimeServer, TimelineSurvivesLostPps) {
  TimeServerSimConfig c;
  c.frame_loss_probability = 0.05;
  const TimeServerOutput out = simulate_time_server(c, kStart, kStart + 120 * kUsPerSecond, {}, 11);
  int lost_pps = 0;
  for (const auto& f : out.frames) lost_pps += (f.id == 0x080 && f.lost);
  ASSERT_GT(lost_pps, 0) << "choose a seed that loses a PPS";
  TstUs second = -1;
  std::uint32_t last_us = 0;
  bool pps_since_last_pulse = false;
  int checked = 0;
  for (const auto& f : out.frames) {
    if (f.lost) continue;
    if (f.id == 0x080) {
      second = static_cast<TstUs>(le64(f.data.data()));
      pps_since_last_pulse = true;
    } else if (f.id == 0x081 && second >= 0) {
      const std::uint32_t seq = le32(f.data.data()), us = le32(f.data.data() + 4);
      // The offset went backwards without a PPS in between: that PPS was lost.
      if (!pps_since_last_pulse && checked > 0 && us <= last_us) second += kUsPerSecond;
      pps_since_last_pulse = false;
      EXPECT_EQ(second + us, out.imu_pulse_tst_us[seq - c.pulse_seq_at_start]);
      last_us = us;
      ++checked;
    }
  }
  EXPECT_GT(checked, 11000);
}

}  // namespace
}  // namespace armap::sim
