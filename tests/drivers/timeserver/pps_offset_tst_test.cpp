// "µs since the last PPS edge" -> TST: the late-frame edge case, lost PPS bridged by the pulse
// sequence and by host time, sequence restarts and wraps, and a simulated bus with frame loss whose
// true pulse and shutter times (the simulator's ground truth) every resolved TST must equal.
#include "armap/timeserver/pps_offset_tst.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "armap/timeserver/ts_codec.hpp"
#include "armap/sim/sensors/time_server_simulator.hpp"

namespace armap::timeserver {
namespace {

constexpr TstUs kT = 1'778'578'200'000'000;       // a whole second
constexpr HostNs kH = 1'778'578'203'217'000'000;  // the host's realtime clock runs 3.217 s ahead

TEST(TstFromUsSincePps, SameSecond) {
  const PpsAnchor pps{kT, 0, kH};
  EXPECT_EQ(tst_from_us_since_pps(pps, 250'000, kH + 250'300'000), kT + 250'000);
  EXPECT_EQ(tst_from_us_since_pps(pps, 0, kH + 150'000), kT);
  EXPECT_EQ(tst_from_us_since_pps(pps, 999'999, kH + 999'999'000 + 400'000), kT + 999'999);
}

// docs/simulator.md "Known limits": a TS_CAM_FIRED due just before a PPS loses arbitration and goes
// out after the new TS_PPS, its offset still counting from the old edge.
TEST(TstFromUsSincePps, FrameDueBeforeAPpsSentAfterIt) {
  const PpsAnchor new_pps{kT + kUsPerSecond, 0, kH + kNsPerSecond + 150'000};
  const HostNs fired_rx = new_pps.host_ns + 300'000;  // right behind the PPS frame
  EXPECT_EQ(tst_from_us_since_pps(new_pps, 999'800, fired_rx), kT + 999'800);
  // What "newest PPS + offset" would say: a second late.
  EXPECT_EQ(new_pps.second_tst_us + 999'800, kT + 999'800 + kUsPerSecond);
}

TEST(TstFromUsSincePps, LostPpsBridgedByHostTime) {
  const PpsAnchor pps{kT, 0, kH};
  // Two PPS frames lost: the event is 2.0001 s after the last one the host saw.
  EXPECT_EQ(tst_from_us_since_pps(pps, 100, kH + 2'000'100'000 + 700'000), kT + 2 * kUsPerSecond + 100);
  // An event before the anchor (resolved against a PPS that came after it).
  EXPECT_EQ(tst_from_us_since_pps(pps, 900'000, kH - 99'000'000), kT - kUsPerSecond + 900'000);
  // Host clock 0.4 s off over the gap still names the right second; the offset gives the µs.
  EXPECT_EQ(tst_from_us_since_pps(pps, 500'000, kH + 5'500'000'000 + 400'000'000), kT + 5 * kUsPerSecond + 500'000);
}

TEST(TstFromUsSincePps, FreeRunningGridNeedNotBeWholeSeconds) {
  const TstUs free_running = 600'123'457;  // board not GNSS-locked: PPS TSTs are not whole seconds
  const PpsAnchor pps{free_running, 0, 5'000'000'000};
  EXPECT_EQ(tst_from_us_since_pps(pps, 10'000, 5'000'000'000 + 3'010'000'000), free_running + 3'010'000);
}

ImuPulseEvent pulse(std::uint32_t seq, int n) { return {seq, static_cast<std::uint32_t>(n * 10'000)}; }

TEST(PpsOffsetResolver, NothingBeforeTheFirstPps) {
  PpsOffsetResolver r(100);
  EXPECT_FALSE(r.resolve(1000, kH));
  EXPECT_FALSE(r.on_imu_pulse(pulse(1, 0), kH));
  EXPECT_EQ(r.stats().pulses_undated, 1u);
  r.on_pps({kT}, kH);
  EXPECT_EQ(r.on_imu_pulse(pulse(2, 1), kH + 10'200'000), kT + 10'000);
}

// With the host clock stuck (a stalled timestamp source), only the sequence can carry the timeline
// through a lost PPS: rig.md says sequence and offsets are enough, and they are.
TEST(PpsOffsetResolver, SequenceCarriesALostPpsWithoutHostTime) {
  PpsOffsetResolver r(100);
  r.on_pps({kT}, kH);
  std::uint32_t seq = 500;
  for (int n = 0; n < 100; ++n) ASSERT_EQ(r.on_imu_pulse(pulse(seq++, n), kH + n * 10'000'000LL), kT + n * 10'000);
  // TS_PPS of kT + 1 s lost; the host clock freezes at its last value.
  const HostNs frozen = kH + 990'000'000;
  for (int n = 0; n < 100; ++n) {
    ASSERT_EQ(r.on_imu_pulse(pulse(seq++, n), frozen), kT + kUsPerSecond + n * 10'000) << n;
  }
  EXPECT_EQ(r.stats().seconds_bridged, 1u);
  EXPECT_EQ(r.stats().pulses_by_sequence, 199u);
  EXPECT_EQ(r.stats().sequence_breaks, 0u);
  // A lost pulse too (sequence gap of 3) is still exact.
  seq += 2;
  EXPECT_EQ(r.on_imu_pulse(pulse(seq++, 2), frozen), kT + 2 * kUsPerSecond + 20'000);
}

TEST(PpsOffsetResolver, SequenceWrapsAtTwoToThe32) {
  PpsOffsetResolver r(100);
  r.on_pps({kT}, kH);
  EXPECT_EQ(r.on_imu_pulse(pulse(0xFFFFFFFE, 0), kH), kT);
  EXPECT_EQ(r.on_imu_pulse(pulse(0xFFFFFFFF, 1), kH), kT + 10'000);
  EXPECT_EQ(r.on_imu_pulse(pulse(0, 2), kH), kT + 20'000);
  EXPECT_EQ(r.stats().pulses_by_sequence, 2u);
}

// The board restarted: the sequence begins again and no longer matches the offsets, so the host
// clock dates the pulse, and the chain starts over from it.
TEST(PpsOffsetResolver, SequenceRestartFallsBackToHostTime) {
  PpsOffsetResolver r(100);
  r.on_pps({kT}, kH);
  ASSERT_EQ(r.on_imu_pulse(pulse(9000, 5), kH + 50'000'000), kT + 50'000);
  // 3.2 s later, pulse sequence 7 at offset 210000: 7 - 9000 wraps to ~2^32 pulses, beyond any gap.
  const auto t = r.on_imu_pulse(pulse(7, 21), kH + 3'210'300'000);
  EXPECT_EQ(t, kT + 3 * kUsPerSecond + 210'000);
  EXPECT_EQ(r.stats().sequence_breaks, 1u);
  EXPECT_EQ(r.stats().pulses_by_host_time, 2u);  // the first pulse had no predecessor either
  EXPECT_EQ(r.on_imu_pulse(pulse(8, 22), kH + 3'220'300'000), kT + 3 * kUsPerSecond + 220'000);
  EXPECT_EQ(r.stats().pulses_by_sequence, 1u);
}

TEST(PpsOffsetResolver, PpsOffTheGridIsCountedAndFollowed) {
  PpsOffsetResolver r(100);
  r.on_pps({kT}, kH);
  r.on_pps({kT + kUsPerSecond}, kH + kNsPerSecond);
  EXPECT_EQ(r.stats().pps_not_on_grid, 0u);
  // GNSS lock steps the board's time by 0.25 s: the new grid is the board's word.
  r.on_pps({kT + 2 * kUsPerSecond + 250'000}, kH + 2 * kNsPerSecond);
  EXPECT_EQ(r.stats().pps_not_on_grid, 1u);
  EXPECT_EQ(r.resolve(1000, kH + 2 * kNsPerSecond + 1'100'000), kT + 2 * kUsPerSecond + 251'000);
}

// The simulator's bus (its own encoder, seeded frame loss) received with a realistic host clock:
// offset, 50 ppm rate error, 0.1..0.9 ms latency. Every pulse and every shutter the host resolves
// must land on the simulator's true instant, through lost PPS, lost pulses and all.
TEST(PpsOffsetResolver, SimulatedBusMatchesGroundTruth) {
  const TsIds ids;
  sim::TimeServerSimConfig c;
  c.frame_loss_probability = 0.03;
  c.pulse_seq_at_start = 4'294'960'000u;  // wraps during the run
  std::vector<sim::CaptureRequest> captures;
  for (int k = 0; k < 80; ++k) {
    captures.push_back({static_cast<std::uint8_t>(k), kT + 300'000 + k * 747'000, 0x0F});
  }
  const sim::TimeServerOutput bus = sim::simulate_time_server(c, kT, kT + 60 * kUsPerSecond, captures, 11);
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<HostNs> latency_ns(100'000, 900'000);
  PpsOffsetResolver r(100);
  std::size_t pps_lost = 0, pulses_checked = 0, fired_checked = 0;
  for (const sim::CanWireFrame& w : bus.frames) {
    if (w.host_to_ts) continue;
    if (w.lost) {
      if (w.id == ids.pps) ++pps_lost;
      continue;
    }
    const HostNs host_ns = kH + (w.tst_us - kT) * 1000 + (w.tst_us - kT) * 50 / 1000 + latency_ns(rng);
    struct can_frame f {};
    f.can_id = w.id;
    f.len = w.dlc;
    std::memcpy(f.data, w.data.data(), 8);
    const TsDecodeResult d = decode_ts_frame(f, ids);
    ASSERT_TRUE(d.ok());
    if (const auto* p = std::get_if<PpsEvent>(&d.message)) {
      r.on_pps(*p, host_ns);
    } else if (const auto* q = std::get_if<ImuPulseEvent>(&d.message)) {
      const std::uint32_t index = q->sequence - c.pulse_seq_at_start;
      const auto t = r.on_imu_pulse(*q, host_ns);
      ASSERT_TRUE(t);
      ASSERT_EQ(*t, bus.imu_pulse_tst_us[index]) << "pulse " << index;
      ++pulses_checked;
    } else if (const auto* cf = std::get_if<CamFiredEvent>(&d.message)) {
      const auto t = r.resolve(cf->us_since_pps, host_ns);
      ASSERT_TRUE(t);
      ASSERT_EQ(*t, bus.cam_fired_tst_us[cf->capture_id]) << "capture " << int(cf->capture_id);
      ++fired_checked;
    }
  }
  EXPECT_GE(pps_lost, 1u) << "seed gives no lost PPS: the bridging is not exercised";
  EXPECT_GE(r.stats().seconds_bridged, pps_lost);
  EXPECT_GT(pulses_checked, 5700u);
  EXPECT_GT(fired_checked, 70u);
  EXPECT_GT(r.stats().pulses_by_sequence, pulses_checked - 10);
}

}  // namespace
}  // namespace armap::timeserver
