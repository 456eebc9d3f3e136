// Fault specifications (parse, file, errors) and what the plan does record by record.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "armap/config/rig_config.hpp"
#include "armap/replay/fault_plan.hpp"
#include "armap/replay/fault_spec.hpp"
#include "armap/robosense/rs16_protocol.hpp"
#include "armap/robosense/rs_timestamp.hpp"
#include "armap/config/shipped_files.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::replay {
namespace {

using timeserver::TsFrameKind;

TEST(FaultSpec, ParsesKindTimeAndArguments) {
  const Fault f = parse_fault("lidar_loss@12.5:for=3,burst=4,gap=6,lidar=lidar_t");
  EXPECT_EQ(f.kind, FaultKind::kLidarLoss);
  EXPECT_DOUBLE_EQ(f.at_s, 12.5);
  EXPECT_DOUBLE_EQ(f.for_s, 3);
  EXPECT_DOUBLE_EQ(f.end_s(), 15.5);
  EXPECT_DOUBLE_EQ(f.number("burst"), 4);
  EXPECT_DOUBLE_EQ(f.number("gap"), 6);
  EXPECT_EQ(f.lidar, "lidar_t");
  EXPECT_TRUE(f.active_at(12.5));
  EXPECT_FALSE(f.active_at(15.5));
}

TEST(FaultSpec, FillsDefaults) {
  const Fault silent = parse_fault("lidar_silent@4");
  EXPECT_DOUBLE_EQ(silent.for_s, 10);
  EXPECT_TRUE(silent.lidar.empty());
  const Fault corrupt = parse_fault(" lidar_corrupt @ 1 ");
  EXPECT_EQ(corrupt.how, "magic");
  EXPECT_DOUBLE_EQ(corrupt.number("every"), 10);
  const Fault garbage = parse_fault("imu_garbage@2");
  EXPECT_DOUBLE_EQ(garbage.for_s, 0);  // one-shot
  EXPECT_DOUBLE_EQ(garbage.number("bytes"), 64);
  EXPECT_EQ(parse_fault("lidar_foreign@0").from, "127.0.0.77");
}

TEST(FaultSpec, RefusesWhatItCannotDoNamingIt) {
  const auto error_of = [](const std::string& text) {
    try {
      parse_fault(text);
    } catch (const FaultSpecError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("lidar_lost@3").find("unknown kind `lidar_lost`; kinds: lidar_loss,"), std::string::npos);
  EXPECT_NE(error_of("lidar_loss").find("expected KIND@TIME"), std::string::npos);
  EXPECT_NE(error_of("lidar_loss@-1").find("TIME `-1`"), std::string::npos);
  EXPECT_NE(error_of("lidar_loss@x").find("TIME `x`"), std::string::npos);
  EXPECT_NE(error_of("lidar_loss@1:for").find("is not KEY=VALUE"), std::string::npos);
  EXPECT_NE(error_of("lidar_loss@1:burst=0").find("`burst` must be a number in [1,"), std::string::npos);
  EXPECT_NE(error_of("imu_garbage@1:for=2").find("`for` is no argument of imu_garbage (it takes: bytes)"),
            std::string::npos);
  EXPECT_NE(error_of("imu_mute@1:lidar=x").find("`lidar` is no argument"), std::string::npos);
  EXPECT_NE(error_of("lidar_corrupt@1:how=bits").find("`how` must be magic, tail or random"), std::string::npos);
  EXPECT_NE(error_of("lidar_foreign@1:from=300.1.1.1").find("IPv4 address"), std::string::npos);
  EXPECT_NE(error_of("lidar_loss@1:for=nan").find("`for` must be a number"), std::string::npos);
}

TEST(FaultSpec, FileNamesTheLine) {
  armap::test::ScratchDir dir("fault-file");
  const std::string path = dir.path("faults.txt");
  armap::test::write_text(path, "# a field day\nlidar_silent@10:for=5  # the cable\n\npps_stop@3\n");
  const std::vector<Fault> faults = load_fault_file(path);
  ASSERT_EQ(faults.size(), 2u);
  EXPECT_EQ(faults[0].kind, FaultKind::kLidarSilent);
  EXPECT_EQ(faults[1].kind, FaultKind::kPpsStop);
  armap::test::write_text(path, "lidar_silent@10\nimu_gone@3\n");
  try {
    load_fault_file(path);
    FAIL() << "no error";
  } catch (const FaultSpecError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2: fault `imu_gone@3`: unknown kind"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_fault_file(dir.path("none.txt")), FaultSpecError);
}

// Two lidars, MSOP and DIFOP each: routes 0..3 (lidar_h msop, difop, lidar_t msop, difop).
config::RigConfig two_lidar_rig() { return config::load_rig_config(config::default_rig_path()); }

struct PlanFixture : ::testing::Test {
  config::RigConfig rig = two_lidar_rig();
  LidarRoutes routes{rig, rig};

  FaultPlan plan(const std::vector<std::string>& specs) {
    std::vector<Fault> faults;
    for (const std::string& s : specs) faults.push_back(parse_fault(s));
    return FaultPlan(faults, routes, 7);
  }
  // A valid-looking MSOP payload with header time `tst` and counter `seq`.
  static std::vector<std::uint8_t> msop(TstUs tst, std::uint32_t seq) {
    std::vector<std::uint8_t> p(1248, 0x11);
    std::copy(robosense::kMsopMagic.begin(), robosense::kMsopMagic.end(), p.begin());
    const auto t = robosense::encode_rs_timestamp(tst);
    std::copy(t.begin(), t.end(), p.begin() + robosense::kMsopTimeOffset);
    p[robosense::kMsopSequenceOffset] = static_cast<std::uint8_t>(seq);
    return p;
  }
};

TEST_F(PlanFixture, LossDropsBurstsOnlyOfItsLidarInItsWindow) {
  FaultPlan p = plan({"lidar_loss@1:for=1,burst=3,gap=2,lidar=lidar_h"});
  std::vector<OutgoingDatagram> out;
  std::vector<int> sent_h, sent_t;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.5 + k * 0.05;  // 0.5 .. 2.45 s
    out.clear();
    p.on_lidar_datagram(t, 0, msop(0, static_cast<std::uint32_t>(k)), out);
    sent_h.push_back(static_cast<int>(out.size()));
    out.clear();
    p.on_lidar_datagram(t, 2, msop(0, static_cast<std::uint32_t>(k)), out);
    sent_t.push_back(static_cast<int>(out.size()));
  }
  // In [1, 2): datagrams 10..29, in bursts of 3 dropped then 2 sent.
  for (int k = 0; k < 40; ++k) {
    const bool in_window = k >= 10 && k < 30;
    const bool dropped = in_window && (k - 10) % 5 < 3;
    EXPECT_EQ(sent_h[static_cast<std::size_t>(k)], dropped ? 0 : 1) << k;
    EXPECT_EQ(sent_t[static_cast<std::size_t>(k)], 1) << k;
  }
  p.finish(3.0);
  const FaultTimeline& t = p.timeline()[0];
  EXPECT_TRUE(t.began && t.ended);
  EXPECT_DOUBLE_EQ(t.began_recorded_s, 1.0);
  EXPECT_DOUBLE_EQ(t.ended_recorded_s, 2.0);
  EXPECT_EQ(t.items, 12u);
  EXPECT_EQ(t.effect, "12 datagrams dropped");
  FaultPlan one = plan({"pps_loss@0"});
  EXPECT_TRUE(one.drop_time_server_frame(0.5, TsFrameKind::kPps));
  one.finish(1.0);
  EXPECT_EQ(one.timeline()[0].effect, "1 frame lost on the CAN bus");
}

TEST_F(PlanFixture, ReorderSwapsPairsAndLosesNothing) {
  FaultPlan p = plan({"lidar_reorder@0:for=1"});
  std::vector<OutgoingDatagram> out;
  for (std::uint32_t k = 0; k < 7; ++k) p.on_lidar_datagram(0.1 * k, 0, msop(0, k), out);
  // The 7th (k=6) is held; the window ends and the next datagram releases it first.
  p.on_lidar_datagram(1.5, 0, msop(0, 7), out);
  std::vector<int> order;
  for (const OutgoingDatagram& d : out) order.push_back(d.payload[robosense::kMsopSequenceOffset]);
  EXPECT_EQ(order, (std::vector<int>{1, 0, 3, 2, 5, 4, 6, 7}));
}

TEST_F(PlanFixture, DuplicateAndCorruptEveryNth) {
  FaultPlan p = plan({"lidar_duplicate@0:for=10,every=2", "lidar_corrupt@0:for=10,every=3,how=tail"});
  std::vector<OutgoingDatagram> out;
  const std::vector<std::uint8_t> clean = msop(0, 0);
  for (int k = 0; k < 6; ++k) p.on_lidar_datagram(0.01 * k, 2, clean, out);
  EXPECT_EQ(out.size(), 9u);  // 6 + 3 copies
  const auto damaged = std::count_if(out.begin(), out.end(), [&](const OutgoingDatagram& d) { return d.payload != clean; });
  EXPECT_EQ(damaged, 3);  // k=2 once, k=5 (also duplicated) twice
}

TEST_F(PlanFixture, ClockFaultsRewriteTheHeaderTime) {
  FaultPlan p = plan({"lidar_clock_step@0:for=1,step=1.5", "lidar_unsynced@2:for=1"});
  const TstUs t0 = 1'797'000'000'000'000;
  std::vector<OutgoingDatagram> out;
  p.on_lidar_datagram(0.5, 0, msop(t0, 0), out);
  p.on_lidar_datagram(2.5, 0, msop(t0, 1), out);
  p.on_lidar_datagram(3.5, 0, msop(t0, 2), out);
  ASSERT_EQ(out.size(), 3u);
  robosense::RsTimestamp ts;
  ASSERT_TRUE(robosense::parse_rs_timestamp(out[0].payload.data() + robosense::kMsopTimeOffset, ts));
  EXPECT_EQ(ts.tst_us, t0 + 1'500'000);
  ASSERT_TRUE(robosense::parse_rs_timestamp(out[1].payload.data() + robosense::kMsopTimeOffset, ts));
  EXPECT_EQ(ts.utc.year, 2017);
  ASSERT_TRUE(robosense::parse_rs_timestamp(out[2].payload.data() + robosense::kMsopTimeOffset, ts));
  EXPECT_EQ(ts.tst_us, t0);  // synced again
}

TEST_F(PlanFixture, ForeignDatagramsAtTheirRate) {
  FaultPlan p = plan({"lidar_foreign@1:for=1,rate=20"});
  std::vector<OutgoingDatagram> out;
  for (int k = 0; k <= 30; ++k) p.foreign_due(k * 0.1, out);
  EXPECT_EQ(out.size(), 20u);
  EXPECT_EQ(p.foreign_source(), "127.0.0.77");
  std::set<std::size_t> routes_hit;
  for (const OutgoingDatagram& d : out) routes_hit.insert(d.route);
  EXPECT_EQ(routes_hit.size(), 4u);  // both lidars, both ports
}

TEST_F(PlanFixture, TimeServerFramesLostByKindAndCount) {
  FaultPlan p = plan({"pps_loss@2:count=2", "pulse_loss@0:count=3", "pps_stop@10:for=2"});
  int pps_lost = 0, pulses_lost = 0;
  for (int k = 0; k < 20; ++k) {
    pps_lost += p.drop_time_server_frame(k, TsFrameKind::kPps) ? 1 : 0;
    for (int j = 0; j < 5; ++j) pulses_lost += p.drop_time_server_frame(k + 0.1 * j, TsFrameKind::kImuPulse) ? 1 : 0;
    EXPECT_FALSE(p.drop_time_server_frame(k, TsFrameKind::kStatus));
  }
  EXPECT_EQ(pps_lost, 2 + 2);  // seconds 2, 3 (pps_loss) and 10, 11 (pps_stop)
  EXPECT_EQ(pulses_lost, 3);
}

TEST_F(PlanFixture, DeviceStepsComeOnceInOrderAndAreUndoneAtTheEnd) {
  FaultPlan p = plan({"imu_unplug@2:for=3", "imu_garbage@1:bytes=50", "can_gone@4:for=100"});
  EXPECT_TRUE(p.actions_due(0.5).empty());
  std::vector<DueAction> a = p.actions_due(2.0);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].action, DeviceAction::kImuGarbage);
  EXPECT_EQ(a[0].bytes.size(), 50u);
  EXPECT_EQ(std::count(a[0].bytes.begin(), a[0].bytes.end(), 0xFA), 0);  // no stray preamble
  EXPECT_EQ(a[1].action, DeviceAction::kImuUnplug);
  EXPECT_TRUE(p.actions_due(2.1).empty());
  a = p.actions_due(5.0);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].action, DeviceAction::kImuReplug);
  EXPECT_EQ(a[1].action, DeviceAction::kCanGone);
  a = p.finish(6.0);  // the bundle ends with the bus still gone: it comes back
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].action, DeviceAction::kCanBack);
  EXPECT_DOUBLE_EQ(p.timeline()[2].ended_recorded_s, 6.0);
}

TEST_F(PlanFixture, EachCameraFaultTakesOneTrigger) {
  FaultPlan p = plan({"lens_fail@5:lens=3", "no_fired@5"});
  EXPECT_FALSE(p.on_trigger(4.0).fault.has_value());
  const CameraFaultDecision first = p.on_trigger(6.0);
  ASSERT_TRUE(first.fault.has_value());
  EXPECT_EQ(first.missing_lens, 3);
  const CameraFaultDecision second = p.on_trigger(7.0);
  EXPECT_TRUE(second.no_answer);
  EXPECT_FALSE(p.on_trigger(8.0).fault.has_value());
}

TEST_F(PlanFixture, AnUnknownLidarIsRefusedNamingTheRigsLidars) {
  try {
    plan({"lidar_silent@1:lidar=top"});
    FAIL() << "no error";
  } catch (const FaultSpecError& e) {
    EXPECT_NE(std::string(e.what()).find("no lidar `top` (it has lidar_h, lidar_t)"), std::string::npos) << e.what();
  }
}

TEST_F(PlanFixture, SameSeedSameBytes) {
  auto damaged = [&] {
    FaultPlan p = plan({"lidar_corrupt@0:for=1,every=1,how=random"});
    std::vector<OutgoingDatagram> out;
    p.on_lidar_datagram(0.5, 0, msop(0, 0), out);
    return out.at(0).payload;
  };
  EXPECT_EQ(damaged(), damaged());
}

}  // namespace
}  // namespace armap::replay
