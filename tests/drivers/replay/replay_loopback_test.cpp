// A short simulated office bundle replayed at 4x through the real interfaces into a daemon stand-in
// in this process (daemon_stand_in.hpp): a real Mti3Session configures the emulator, every UDP
// payload arrives in order per socket from the lidar's own address, every IMU byte and every CAN
// frame arrives, a trigger is answered after its images are staged. The test's oracle reads the
// bundle itself (net::PcapSource, the raw imu.xbus, can.log); then the recording check is shown
// to pass on the stand-in's recording and to name what is missing from damaged copies of it.
// Runs inside a network namespace with the rig's addresses on lo (run_in_netns.sh).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/captures_log.hpp"
#include "armap/io/candump_reader.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/pcap_writer.hpp"
#include "armap/net/pcap_source.hpp"
#include "armap/replay/recording_check.hpp"
#include "armap/replay/replay_rig.hpp"
#include "armap/replay/replay_session.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"
#include "armap/test/sim_bundle.hpp"
#include "daemon_stand_in.hpp"

namespace armap::replay {
namespace {

namespace fs = std::filesystem;
constexpr double kSeconds = 6.0;

// Gives the bundle's captures four lens images each (the simulator renders none).
void add_images(const std::string& bundle) {
  const std::string path = bundle + "/" + bundle::kCapturesJsonl;
  bundle::CapturesLog log = bundle::read_captures_log(path);
  ASSERT_FALSE(log.captures.empty()) << "the simulated walk took no capture";
  std::string text;
  for (CaptureEvent& c : log.captures) {
    c.status = CaptureStatus::kOk;
    c.files.clear();
    for (int k = 0; k < 4; ++k) {
      const std::string rel = "camera/" + std::to_string(c.capture_id) + "/lens" + std::to_string(k) + ".jpg";
      armap::test::write_text(bundle + "/" + rel, "\xFF\xD8\xFF\xE0 capture " + std::to_string(c.capture_id) +
                                                      " lens " + std::to_string(k));
      c.files.push_back(rel);
    }
    text += bundle::format_capture_line(c);
  }
  armap::test::write_text(path, text);
}

class ReplayLoopback : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new armap::test::ScratchDir("armap_replay_loopback");
    bundle_ = armap::test::simulate_office(dir_->path("bundle"), 5, kSeconds);
    add_images(bundle_);
  }
  static void TearDownTestSuite() { delete dir_; }

  static inline armap::test::ScratchDir* dir_ = nullptr;
  static inline std::string bundle_;
};

// The bundle's lidar payloads per UdpSource binding, read with the decoders' own pcap source.
std::map<std::uint16_t, std::vector<std::vector<std::uint8_t>>> bundle_payloads(const std::string& bundle,
                                                                               const config::RigConfig& rig) {
  net::PcapSourceOptions o;
  o.bindings = net::lidar_bindings(rig, net::BindAddress::kRigHostIp);
  o.match_source_ip = true;
  net::PcapSource src(bundle + "/lidar.pcap", o);
  net::DatagramBatch batch;
  std::map<std::uint16_t, std::vector<std::vector<std::uint8_t>>> out;
  while (src.next(batch) > 0) {
    for (const net::Datagram& d : batch) out[d.binding].emplace_back(d.payload().begin(), d.payload().end());
    batch.clear();
  }
  return out;
}

// The ts->host frames of can.log the replay plays: all but the recorded TS_CAM_FIRED (they answered
// the recorded triggers, which are not sent; the replay answers the daemon's own ones live).
std::vector<struct can_frame> bundle_ts_frames(const std::string& bundle, const config::RigConfig& rig,
                                               std::size_t& recorded_fired) {
  io::CandumpReader r(bundle + "/can.log");
  io::CanLogRecord rec;
  std::vector<struct can_frame> out;
  recorded_fired = 0;
  while (r.next(rec)) {
    timeserver::LoggedCanFrame f;
    if (!timeserver::from_can_log_record(rec, rig.time_server.ids, f, nullptr) ||
        f.direction != timeserver::CanDirection::kTsToHost) {
      continue;
    }
    if ((f.frame.can_id & CAN_SFF_MASK) == rig.time_server.ids.cam_fired) {
      ++recorded_fired;
      continue;
    }
    out.push_back(f.frame);
  }
  return out;
}

bool same(const struct can_frame& a, const struct can_frame& b) {
  return a.can_id == b.can_id && a.len == b.len && std::equal(a.data, a.data + a.len, b.data);
}

TEST_F(ReplayLoopback, EveryPayloadImuByteAndCanFrameArrivesAt4xAndTheTriggerIsAnswered) {
  const armap::test::ScratchDir run("armap_replay_run");
  const config::RigConfig bundle_rig = bundle::BundleReader(bundle_).rig();
  const config::RigConfig rig = daemon_rig(bundle_rig, daemon_rig_paths(run.path(), run.path("rec"), ::getpid()));
  fs::create_directories(rig.camera.directory);

  ReplaySessionOptions o;
  o.bundle_dir = bundle_;
  o.target_rig = rig;
  o.speed = ReplaySpeed::times(4);
  o.imu_configure_timeout = std::chrono::seconds(20);
  o.sent_log_dir = run.path("sent");
  ReplaySession session(o);
  test::DaemonStandIn daemon(rig, run.path("rec"), 2, 1);
  daemon.staging_dir = rig.camera.directory;
  ASSERT_TRUE(session.wait_for_imu_configuration()) << "a real Mti3Session configures the emulator";
  const ReplaySummary s = session.play();
  session.serve(std::chrono::milliseconds(500));
  session.write_sent_log();
  daemon.stop();
  ASSERT_FALSE(s.aborted) << s.abort_reason;
  EXPECT_NEAR(s.wall_s, s.recorded_s / 4, 0.25) << "4x";
  EXPECT_GT(s.recorded_s, kSeconds - 0.5);

  // Lidar: per socket, the bundle's payloads in the bundle's order, from the lidar's own address.
  const auto want = bundle_payloads(bundle_, bundle_rig);
  ASSERT_EQ(want.size(), 4u);
  for (const auto& [binding, payloads] : want) {
    const net::UdpBinding& b = daemon.udp().bindings()[binding];
    EXPECT_EQ(daemon.payloads[binding], payloads) << b.label;
    io::Ipv4Address lidar_ip{};
    io::parse_ipv4(rig.lidars[static_cast<std::size_t>(b.lidar_index)].lidar_ip, lidar_ip);
    for (const io::UdpEndpoint& from : daemon.senders[binding]) {
      ASSERT_EQ(from, (io::UdpEndpoint{lidar_ip, b.port})) << b.label << ": the lidar's address and port";
    }
    EXPECT_EQ(daemon.udp().stats(binding).kernel_drops, 0u) << b.label;
  }

  // IMU: every byte of imu.xbus, in order, as the recorder reads it after GoToMeasurement.
  EXPECT_EQ(daemon.imu_bytes, armap::test::read_file(bundle_ + "/imu.xbus"));
  EXPECT_EQ(s.imu.messages_sent, session.imu_stream().messages());
  EXPECT_EQ(s.imu.messages_not_sent, 0u);

  // CAN: every ts->host frame of can.log in order, with the one TS_CAM_FIRED answer where it fell.
  const std::vector<struct can_frame>& got = daemon.can_frames;
  const std::uint16_t fired_id = rig.time_server.ids.cam_fired;
  std::size_t answers = 0;
  std::size_t recorded_fired = 0;
  const std::vector<struct can_frame> bundle_frames = bundle_ts_frames(bundle_, bundle_rig, recorded_fired);
  EXPECT_EQ(s.can.recorded_fired_skipped, recorded_fired);
  ASSERT_EQ(got.size(), bundle_frames.size() + 1);
  std::size_t j = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (j < bundle_frames.size() && same(got[i], bundle_frames[j])) {
      ++j;
    } else {
      EXPECT_EQ(got[i].can_id & CAN_SFF_MASK, fired_id) << "the only extra frame is the answer, at " << i;
      ++answers;
    }
  }
  EXPECT_EQ(j, bundle_frames.size());
  EXPECT_EQ(answers, 1u);

  // Camera: answered with the trigger's id and mask, after the images were staged, dated from the
  // replay clock (4x: 4 µs of the recording per µs of wall time since the PPS arrived; the two
  // arrivals are the kernel's stamps, so only the replayer's own send jitter is in the margin).
  ASSERT_TRUE(daemon.fired.has_value());
  EXPECT_EQ(daemon.fired->fired.lens_mask, 0x0F);
  EXPECT_TRUE(daemon.fired->images_were_staged);
  const double wall_us = static_cast<double>(daemon.fired->host_ns - daemon.fired->last_pps_host_ns) / 1000.0;
  EXPECT_NEAR(daemon.fired->fired.us_since_pps, std::min(4 * wall_us, 999'999.0), 4 * 20'000.0);
  EXPECT_EQ(s.camera.triggers, 1u);
  EXPECT_EQ(s.camera.answered, 1u);
  EXPECT_EQ(s.camera.images_staged, 4u);
  EXPECT_EQ(s.camera.capture_ids, (std::vector<std::uint32_t>{1}));
  const std::vector<CaptureEvent> captures = bundle::read_captures_log(bundle_ + "/" + bundle::kCapturesJsonl).captures;
  EXPECT_EQ(armap::test::read_text(rig.camera.directory + "/camera/1/lens3.jpg"),
            armap::test::read_text(bundle_ + "/" + captures[0].files[3]));

  // The recording check on what the stand-in recorded: all there.
  RecordingCheckInput in;
  in.bundle_dir = bundle_;
  in.bundle_options = session.bundle_open_options();
  in.routes = &session.routes();
  in.target_rig = &rig;
  in.sent = &session.sent();
  in.imu = &session.imu_stream();
  in.record_dir = run.path("rec");
  const RecordingCheck ok = check_recording(in);
  EXPECT_TRUE(ok.ok()) << ok.first_failure();
  ASSERT_EQ(ok.streams.size(), 6u);
  for (const StreamCheck& c : ok.streams) {
    EXPECT_EQ(c.found, c.sent) << c.stream;
    EXPECT_GT(c.sent, 0u) << c.stream;
  }

  // Damaged copies of the recording: each check names the first item missing.
  const std::string damaged = run.path("damaged");
  auto copy = [&] { armap::test::copy_bundle(run.path("rec"), damaged); };
  {
    copy();  // the 100th datagram of the recording lost
    io::PcapReader r(run.path("rec") + "/lidar.pcap");
    io::PcapWriter w(damaged + "/lidar.pcap");
    io::PcapRecord rec;
    for (int k = 1; r.next(rec); ++k) {
      if (k != 100) w.write(rec.host_ns, rec.data);
    }
    w.close();
    const RecordingCheck c = check_recording({in.bundle_dir, in.bundle_options, in.routes, in.target_rig, in.sent,
                                              in.imu, damaged});
    EXPECT_FALSE(c.ok());
    EXPECT_NE(c.first_failure().find(": datagram "), std::string::npos) << c.first_failure();
    std::uint64_t missing = 0, extra = 0;
    for (const StreamCheck& sc : c.streams) {
      missing += sc.missing;
      extra += sc.extra;
    }
    EXPECT_EQ(missing, 1u) << "one lost datagram is one missing, not every one after it";
    EXPECT_EQ(extra, 0u);
    EXPECT_NE(c.first_failure().find("is not in " + damaged + "/lidar.pcap"), std::string::npos) << c.first_failure();
  }
  {
    copy();  // one IMU byte changed
    std::vector<std::uint8_t> imu = armap::test::read_file(damaged + "/imu.xbus");
    imu[imu.size() / 2] ^= 0x40;
    armap::test::write_file(damaged + "/imu.xbus", imu);
    const RecordingCheck c = check_recording({in.bundle_dir, in.bundle_options, in.routes, in.target_rig, in.sent,
                                              in.imu, damaged});
    EXPECT_FALSE(c.ok());
    EXPECT_NE(c.first_failure().find("imu: byte " + std::to_string(imu.size() / 2) + " of " + std::to_string(imu.size())),
              std::string::npos)
        << c.first_failure();
  }
  {
    copy();  // the 10th line of can.log lost
    const std::string text = armap::test::read_text(run.path("rec") + "/can.log");
    std::string kept;
    std::size_t line = 0, start = 0;
    for (std::size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) {
      if (++line != 10) kept += text.substr(start, nl + 1 - start);
    }
    armap::test::write_text(damaged + "/can.log", kept);
    const RecordingCheck c = check_recording({in.bundle_dir, in.bundle_options, in.routes, in.target_rig, in.sent,
                                              in.imu, damaged});
    EXPECT_FALSE(c.ok());
    EXPECT_NE(c.first_failure().find("can: frame 10 of "), std::string::npos) << c.first_failure();
    EXPECT_EQ(c.streams.back().missing, 1u);
  }
}

}  // namespace
}  // namespace armap::replay
