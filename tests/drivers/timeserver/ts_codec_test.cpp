// The time-server codec against rig.md's CAN table, byte by byte, both directions; every way a
// frame can be wrong; random frames; and the simulator's bus (an independent encoder) decoded.
#include "armap/timeserver/ts_codec.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "armap/sim/sensors/time_server_simulator.hpp"
#include "ts_test_util.hpp"

namespace armap::timeserver {
namespace {

using test::raw_frame;

const TsIds kIds{};  // rig.md's ids: 0x080 0x081 0x082 0x083 0x090

bool same_frame(const struct can_frame& a, const struct can_frame& b) {
  return a.can_id == b.can_id && a.len == b.len && std::memcmp(a.data, b.data, a.len) == 0;
}

TEST(TsCodec, PpsIsLittleEndianU64) {
  const auto r = decode_ts_frame(raw_frame(0x080, {0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01}), kIds);
  ASSERT_TRUE(r.ok()) << to_string(r.error);
  EXPECT_EQ(std::get<PpsEvent>(r.message).tst_us, 0x0102030405060708);
  // 2026-05-12T09:30:00Z = 1778578200 s, as the sim's runs start.
  const struct can_frame f = encode_ts_frame(PpsEvent{1'778'578'200'000'000}, kIds);
  EXPECT_TRUE(same_frame(f, raw_frame(0x080, {0x00, 0xF6, 0xD0, 0x81, 0x9B, 0x51, 0x06, 0x00})));
}

TEST(TsCodec, ImuPulseSequenceThenOffset) {
  const auto r = decode_ts_frame(raw_frame(0x081, {0x78, 0x56, 0x34, 0x12, 0x3F, 0x42, 0x0F, 0x00}), kIds);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(std::get<ImuPulseEvent>(r.message), (ImuPulseEvent{0x12345678, 999999}));
  EXPECT_TRUE(same_frame(encode_ts_frame(ImuPulseEvent{0xFFFFFFFF, 990000}, kIds),
                         raw_frame(0x081, {0xFF, 0xFF, 0xFF, 0xFF, 0x30, 0x1B, 0x0F, 0x00})));
}

TEST(TsCodec, CamFiredIdMaskZeroOffset) {
  const auto r = decode_ts_frame(raw_frame(0x082, {0x07, 0x0B, 0x00, 0x00, 0x10, 0x27, 0x00, 0x00}), kIds);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(std::get<CamFiredEvent>(r.message), (CamFiredEvent{7, 0x0B, 10000}));
  EXPECT_TRUE(same_frame(encode_ts_frame(CamFiredEvent{0xFE, 0x0F, 1}, kIds),
                         raw_frame(0x082, {0xFE, 0x0F, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00})));
}

TEST(TsCodec, StatusFlagsSatellitesUptime) {
  const auto r = decode_ts_frame(raw_frame(0x083, {0x0D, 0x0C, 0x00, 0x00, 0x58, 0x02, 0x00, 0x00}), kIds);
  ASSERT_TRUE(r.ok());
  const auto s = std::get<StatusEvent>(r.message);
  EXPECT_EQ(s, (StatusEvent{0x0D, 12, 600}));
  EXPECT_TRUE(s.gnss_locked());
  EXPECT_FALSE(s.holdover());
  EXPECT_TRUE(s.lidar_pps_out());
  EXPECT_TRUE(s.camera_ready());
  // Undefined flag bits are kept as sent, not refused.
  const auto high = decode_ts_frame(raw_frame(0x083, {0xF2, 0, 0, 0, 0, 0, 0, 0}), kIds);
  ASSERT_TRUE(high.ok());
  EXPECT_TRUE(std::get<StatusEvent>(high.message).holdover());
  EXPECT_EQ(std::get<StatusEvent>(high.message).flags, 0xF2);
}

TEST(TsCodec, HostCamTriggerIsTwoBytes) {
  const struct can_frame f = encode_ts_frame(CamTriggerCommand{3, 0x0F}, kIds);
  EXPECT_TRUE(same_frame(f, raw_frame(0x090, {0x03, 0x0F})));
  const auto r = decode_ts_frame(f, kIds);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(std::get<CamTriggerCommand>(r.message), (CamTriggerCommand{3, 0x0F}));
  EXPECT_EQ(frame_direction(TsFrameKind::kCamTrigger), CanDirection::kHostToTs);
  EXPECT_EQ(frame_direction(TsFrameKind::kCamFired), CanDirection::kTsToHost);
}

TEST(TsCodec, EveryWrongDlcIsRefused) {
  for (const std::uint16_t id : {0x080, 0x081, 0x082, 0x083, 0x090}) {
    const auto kind = frame_kind_of(id, kIds);
    ASSERT_TRUE(kind);
    for (int dlc = 0; dlc <= 15; ++dlc) {
      const auto r = decode_ts_frame(raw_frame(id, {}, dlc), kIds);
      if (dlc == expected_dlc(*kind)) {
        EXPECT_TRUE(r.ok()) << frame_name(*kind) << " DLC " << dlc;
      } else {
        EXPECT_EQ(r.error, TsFrameError::kWrongDlc) << frame_name(*kind) << " DLC " << dlc;
      }
    }
  }
}

TEST(TsCodec, OffsetsBeyondASecondAreRefused) {
  // 999999 is the last valid µs; 1000000 and 0xFFFFFFFF are not.
  EXPECT_TRUE(decode_ts_frame(encode_ts_frame(ImuPulseEvent{1, 999999}, kIds), kIds).ok());
  EXPECT_EQ(decode_ts_frame(encode_ts_frame(ImuPulseEvent{1, 1000000}, kIds), kIds).error,
            TsFrameError::kOffsetOutOfRange);
  EXPECT_TRUE(decode_ts_frame(encode_ts_frame(CamFiredEvent{1, 0x0F, 999999}, kIds), kIds).ok());
  EXPECT_EQ(decode_ts_frame(encode_ts_frame(CamFiredEvent{1, 0x0F, 0xFFFFFFFF}, kIds), kIds).error,
            TsFrameError::kOffsetOutOfRange);
}

TEST(TsCodec, FlagsAndIdsAreRefusedWithTheirReason) {
  const std::initializer_list<std::uint8_t> eight = {0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(decode_ts_frame(raw_frame(0x080 | CAN_EFF_FLAG, eight), kIds).error, TsFrameError::kExtendedId);
  EXPECT_EQ(decode_ts_frame(raw_frame(0x081 | CAN_RTR_FLAG, {}, 8), kIds).error, TsFrameError::kRemoteFrame);
  EXPECT_EQ(decode_ts_frame(raw_frame(CAN_ERR_FLAG | 0x40, eight), kIds).error, TsFrameError::kErrorFrame);
  EXPECT_EQ(decode_ts_frame(raw_frame(0x084, eight), kIds).error, TsFrameError::kUnknownId);
  EXPECT_EQ(decode_ts_frame(raw_frame(0x000, eight), kIds).error, TsFrameError::kUnknownId);
  // A "standard" id with bits above bit 10 set is no frame a classic bus carries, whatever its low bits.
  EXPECT_EQ(decode_ts_frame(raw_frame(0x12345080, eight), kIds).error, TsFrameError::kUnknownId);
  EXPECT_EQ(decode_ts_frame(raw_frame(0x082, {1, 0x0F, 0x01, 0, 0, 0, 0, 0}), kIds).error,
            TsFrameError::kReservedNotZero);
  EXPECT_EQ(decode_ts_frame(raw_frame(0x083, {1, 3, 0, 0x80, 0, 0, 0, 0}), kIds).error, TsFrameError::kReservedNotZero);
  EXPECT_EQ(decode_ts_frame(raw_frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0x80}), kIds).error, TsFrameError::kTstOutOfRange);
}

TEST(TsCodec, IdsComeFromTheRigFile) {
  TsIds moved;
  moved.pps = 0x100;
  moved.cam_trigger = 0x101;
  const struct can_frame pps = raw_frame(0x100, {1, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_TRUE(decode_ts_frame(pps, moved).ok());
  EXPECT_EQ(decode_ts_frame(pps, kIds).error, TsFrameError::kUnknownId);
  EXPECT_EQ(decode_ts_frame(raw_frame(0x080, {1, 0, 0, 0, 0, 0, 0, 0}), moved).error, TsFrameError::kUnknownId);
  EXPECT_EQ(encode_ts_frame(CamTriggerCommand{1, 1}, moved).can_id, 0x101u);
}

TEST(TsCodec, DescriptionsNameTheFrameAndWhatWasWrong) {
  const struct can_frame short_pulse = raw_frame(0x081, {1, 2, 3, 4, 5, 6, 7});
  EXPECT_EQ(describe_ts_frame_error(short_pulse, decode_ts_frame(short_pulse, kIds).error, kIds),
            "id 0x081 (TS_IMU_PULSE) DLC 7: wrong-dlc, expected DLC 8");
  const struct can_frame late = encode_ts_frame(CamFiredEvent{1, 0x0F, 1234567}, kIds);
  EXPECT_EQ(describe_ts_frame_error(late, decode_ts_frame(late, kIds).error, kIds),
            "id 0x082 (TS_CAM_FIRED) DLC 8: offset-out-of-range, µs since PPS 1234567 > 999999");
  const struct can_frame ext = raw_frame(0x1ABCDE | CAN_EFF_FLAG, {1});
  EXPECT_EQ(describe_ts_frame_error(ext, decode_ts_frame(ext, kIds).error, kIds),
            "id 0x001ABCDE DLC 1: extended-id, the time-server bus uses 11-bit ids only");
}

TEST(TsCodec, CountsByReason) {
  TsFrameErrorCounts counts;
  EXPECT_EQ(counts.summary(), "none");
  counts.add(TsFrameError::kWrongDlc);
  counts.add(TsFrameError::kUnknownId);
  counts.add(TsFrameError::kWrongDlc);
  counts.add(TsFrameError::kNone);  // a good frame counts nowhere
  EXPECT_EQ(counts.total(), 3u);
  EXPECT_EQ(counts.count(TsFrameError::kWrongDlc), 2u);
  EXPECT_EQ(counts.summary(), "unknown-id 1, wrong-dlc 2");
}

// Random frames, biased toward the rig's ids so every decoder branch sees garbage: a frame is
// either refused with a reason, or decodes to a message that encodes back to the same bytes (the
// payload has no bit the decoder ignores).
TEST(TsCodec, RandomFramesRefuseOrRoundTrip) {
  std::mt19937_64 rng(20260512);
  const std::uint32_t ids[] = {0x080, 0x081, 0x082, 0x083, 0x090, 0x084, 0x7FF};
  std::uint64_t ok = 0;
  TsFrameErrorCounts counts;
  for (int i = 0; i < 200000; ++i) {
    struct can_frame f {};
    const std::uint64_t pick = rng();
    f.can_id = ids[pick % 7];
    if ((pick >> 8) % 16 == 0) f.can_id |= CAN_EFF_FLAG;
    if ((pick >> 12) % 32 == 0) f.can_id |= CAN_RTR_FLAG;
    if ((pick >> 17) % 64 == 0) f.can_id = static_cast<std::uint32_t>(rng());
    f.len = (pick >> 24) % 4 == 0 ? static_cast<std::uint8_t>((pick >> 26) % 16) : (f.can_id == 0x090 ? 2 : 8);
    std::uint64_t payload = rng();
    // Bias the offset field toward the [0, 999999] edge and zero the reserved bytes half the time.
    if ((pick >> 32) % 2 == 0) payload = (payload & 0x000FFFFF0000FFFFULL);
    std::memcpy(f.data, &payload, 8);
    const TsDecodeResult r = decode_ts_frame(f, kIds);
    counts.add(r.error);
    if (!r.ok()) continue;
    ++ok;
    ASSERT_TRUE(same_frame(encode_ts_frame(r.message, kIds), f)) << "frame " << i;
  }
  // Both outcomes must occur for the property to mean anything.
  EXPECT_GT(ok, 10000u);
  EXPECT_GT(counts.total(), 10000u);
  for (int e = 1; e < kTsFrameErrorCount; ++e) {
    EXPECT_GT(counts.count(static_cast<TsFrameError>(e)), 0u) << to_string(static_cast<TsFrameError>(e));
  }
}

// The simulator's time server writes its frames with its own encoder (sim/sensors); everything it
// puts on the bus must decode, and decode to what it meant.
TEST(TsCodec, DecodesTheSimulatedBus) {
  sim::TimeServerSimConfig c;
  c.frame_loss_probability = 0.0;
  c.pulse_seq_at_start = 4294967200u;  // wraps inside the run
  const TstUs start = 1'778'578'200'000'000;
  std::vector<sim::CaptureRequest> captures = {{5, start + 2'400'000, 0x0F}, {6, start + 7'999'000, 0x05}};
  const sim::TimeServerOutput out = sim::simulate_time_server(c, start, start + 10 * kUsPerSecond, captures, 7);
  TstUs last_pps = 0;
  std::size_t pulse = 0, fired = 0, triggers = 0, status = 0;
  for (const sim::CanWireFrame& w : out.frames) {
    struct can_frame f {};
    f.can_id = w.id;
    f.len = w.dlc;
    std::memcpy(f.data, w.data.data(), 8);
    const TsDecodeResult r = decode_ts_frame(f, kIds);
    ASSERT_TRUE(r.ok()) << describe_ts_frame_error(f, r.error, kIds);
    if (const auto* p = std::get_if<PpsEvent>(&r.message)) {
      last_pps = p->tst_us;
    } else if (const auto* q = std::get_if<ImuPulseEvent>(&r.message)) {
      EXPECT_EQ(last_pps + q->us_since_pps, out.imu_pulse_tst_us[pulse]);
      EXPECT_EQ(q->sequence, static_cast<std::uint32_t>(c.pulse_seq_at_start + pulse));
      ++pulse;
    } else if (const auto* cf = std::get_if<CamFiredEvent>(&r.message)) {
      EXPECT_EQ(cf->capture_id, captures[fired].capture_id);
      EXPECT_EQ(cf->lens_mask, captures[fired].lens_mask);
      // The sim counts the offset from the whole second at or before the fire.
      const TstUs fire = out.cam_fired_tst_us[fired];
      EXPECT_EQ(static_cast<TstUs>(cf->us_since_pps), fire % kUsPerSecond);
      ++fired;
    } else if (const auto* t = std::get_if<CamTriggerCommand>(&r.message)) {
      EXPECT_TRUE(w.host_to_ts);
      EXPECT_EQ(t->capture_id, captures[triggers].capture_id);
      ++triggers;
    } else if (std::holds_alternative<StatusEvent>(r.message)) {
      ++status;
    }
  }
  EXPECT_EQ(pulse, 1000u);
  EXPECT_EQ(fired, 2u);
  EXPECT_EQ(triggers, 2u);
  EXPECT_EQ(status, 10u);
}

}  // namespace
}  // namespace armap::timeserver
