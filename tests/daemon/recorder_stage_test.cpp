// RecorderStage on its own thread, fed through its rings as the receive, IMU and time-server
// threads feed it: the bundle holds every datagram, frame and IMU byte handed over while
// recording, imu.xbus starts at the first message read after the first logged pulse (BundleReader
// pairs by counting from there), the manifest says clean, and a disk under the rig's limit is
// refused with the numbers.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <thread>

#include "armap/bundle/bundle_reader.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/daemon/recorder_stage.hpp"
#include "armap/io/xbus_message.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"
#include "armap/timeserver/ts_codec.hpp"

namespace armap::daemon {
namespace {

config::RigConfig test_rig(const std::string& root) {
  config::RigConfig rig = config::load_rig_config(std::string(std::getenv("ARMAP_SOURCE_DIR")) + "/firmware_config/rig.yaml");
  rig.daemon.bundle_root = root;
  rig.daemon.min_free_disk_mb = 1;
  return rig;
}

struct Harness {
  explicit Harness(const config::RigConfig& r, std::function<void(RecorderStage&)> before_run = {})
      : rig(r), rings(RingSizes{}) {
    RecorderOptions o;
    o.software_version = "recorder_stage_test";
    o.rig_yaml = config::emit_rig_yaml(rig);
    stage = std::make_unique<RecorderStage>(rig, o, rings, health, control, recording);
    if (before_run) before_run(*stage);
    thread = std::thread([this] { stage->run(stop); });
  }
  ~Harness() {
    stop.store(true);
    thread.join();
  }
  SessionAnswer wait_answer() {
    for (int i = 0; i < 500; ++i) {
      if (auto a = control.take_answer()) return *a;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    throw std::runtime_error("the recorder did not answer in 5 s");
  }
  config::RigConfig rig;
  DaemonRings rings;
  DaemonHealth health;
  SessionControl control;
  std::atomic<bool> recording{false}, stop{false};
  std::unique_ptr<RecorderStage> stage;
  std::thread thread;
};

CanFrameItem can_item(const can_frame& f, HostNs t) {
  CanFrameItem c;
  c.host_ns = t;
  c.frame = f;
  return c;
}

ImuBytesItem imu_item(const std::vector<std::uint8_t>& bytes, HostNs t) {
  ImuBytesItem i;
  i.host_ns = t;
  i.size = static_cast<std::uint16_t>(bytes.size());
  std::memcpy(i.bytes.data(), bytes.data(), bytes.size());
  return i;
}

TEST(RecorderStage, RecordsEverythingFromTheFirstPulseOn) {
  test::ScratchDir scratch("recorder_stage");
  Harness h(test_rig(scratch.path()));
  const std::string dir = scratch.path() + "/session";
  h.control.request({SessionRequest::Kind::kStart, 7, "", dir});
  const SessionAnswer started = h.wait_answer();
  ASSERT_TRUE(started.ok) << started.reason;
  EXPECT_EQ(started.request_id, 7U);
  ASSERT_TRUE(h.recording.load());

  const timeserver::TsIds& ids = h.rig.time_server.ids;
  const HostNs t0 = 1'700'000'000'000'000'000;
  const std::vector<std::uint8_t> payload{1, 2, 3, 4};
  const std::vector<std::uint8_t> before = io::xbus_encode(0x36, payload);  // answers a pulse before the first logged
  std::vector<std::uint8_t> first = {0x00, 0x13};                            // line garbage, then a message
  const std::vector<std::uint8_t> m1 = io::xbus_encode(0x36, payload);
  first.insert(first.end(), m1.begin(), m1.end());
  const std::vector<std::uint8_t> second = io::xbus_encode(0x36, std::vector<std::uint8_t>{5, 6});

  // The IMU ring is read before the first pulse has been handed over: it must wait for it.
  ASSERT_TRUE(h.rings.imu_to_recorder.try_push(imu_item(before, t0 + 1'000'000)));
  ASSERT_TRUE(h.rings.imu_to_recorder.try_push(imu_item(first, t0 + 12'000'000)));
  ASSERT_TRUE(h.rings.imu_to_recorder.try_push(imu_item(second, t0 + 22'000'000)));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const can_frame pps = timeserver::encode_ts_frame(timeserver::PpsEvent{1'700'000'000'000'000}, ids);
  const can_frame pulse = timeserver::encode_ts_frame(timeserver::ImuPulseEvent{41, 10'000}, ids);
  // Handed over out of order (a frame the time-server thread sent is logged at its send, one
  // received just before it at the next read): can.log must still be in host-time order.
  ASSERT_TRUE(h.rings.can_to_recorder.try_push(can_item(pulse, t0 + 10'000'000)));
  ASSERT_TRUE(h.rings.can_to_recorder.try_push(can_item(pps, t0)));
  std::vector<std::vector<std::uint8_t>> sent;
  for (int k = 0; k < 300; ++k) {
    std::vector<std::uint8_t> bytes(1248);
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 7 + static_cast<std::size_t>(k));
    ASSERT_TRUE(h.rings.lidar_to_recorder.try_emplace_with([&](LidarDatagramItem& item) {
      item.host_ns = t0 + 2'000'000 + k * 1'000'000;
      io::parse_ipv4("192.168.1.200", item.src.ip);
      item.src.port = 6699;
      io::parse_ipv4("192.168.1.102", item.dst.ip);
      item.dst.port = 6699;
      item.size = 1248;
      std::memcpy(item.bytes.data(), bytes.data(), bytes.size());
    }));
    sent.push_back(bytes);
  }
  h.control.request({SessionRequest::Kind::kStop, 8, "", ""});
  const SessionAnswer stopped = h.wait_answer();
  ASSERT_TRUE(stopped.ok) << stopped.reason;
  EXPECT_EQ(stopped.request_id, 8U);
  EXPECT_FALSE(h.recording.load());

  std::vector<std::uint8_t> expected_imu = m1;
  expected_imu.insert(expected_imu.end(), second.begin(), second.end());
  EXPECT_EQ(test::read_file(dir + "/imu.xbus"), expected_imu);
  const bundle::Manifest m = bundle::read_manifest(dir + "/manifest.json");
  EXPECT_EQ(m.closing_state, bundle::ClosingState::kClean);
  EXPECT_EQ(m.files.at("imu.xbus").records, 2U);
  EXPECT_EQ(m.files.at("can.log").records, 2U);
  EXPECT_EQ(m.files.at("lidar.pcap").records, 300U);

  bundle::BundleReader reader(dir);
  bundle::BundleRecord r;
  std::size_t lidar = 0, can = 0;
  while (reader.next(r)) {
    if (r.kind == bundle::StreamKind::kLidar) {
      ASSERT_LT(lidar, sent.size());
      EXPECT_TRUE(std::equal(r.lidar.udp.payload.begin(), r.lidar.udp.payload.end(), sent[lidar].begin(),
                             sent[lidar].end()))
          << "datagram " << lidar;
      EXPECT_EQ(r.lidar.lidar_index, 0);
      ++lidar;
    }
    if (r.kind == bundle::StreamKind::kCan) {
      EXPECT_EQ(r.host_ns, can == 0 ? t0 : t0 + 10'000'000) << "can.log frame " << can;
      ++can;
    }
  }
  EXPECT_EQ(lidar, sent.size());
  EXPECT_EQ(can, 2U);
}

TEST(RecorderStage, RefusesToStartBelowTheFreeSpaceLimit) {
  test::ScratchDir scratch("recorder_stage");
  config::RigConfig rig = test_rig(scratch.path());
  rig.daemon.min_free_disk_mb = std::int64_t{1} << 40;  // a petabyte: no disk here has it
  Harness h(rig);
  h.control.request({SessionRequest::Kind::kStart, 1, "s", ""});
  const SessionAnswer a = h.wait_answer();
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.reason.find("daemon.min_free_disk_mb"), std::string::npos) << a.reason;
  EXPECT_FALSE(h.recording.load());
  EXPECT_FALSE(std::filesystem::exists(scratch.path() + "/s"));
}

TEST(RecorderStage, SecondStartIsRefusedAndStopWithoutSessionSaysSo) {
  test::ScratchDir scratch("recorder_stage");
  Harness h(test_rig(scratch.path()));
  h.control.request({SessionRequest::Kind::kStop, 1, "", ""});
  EXPECT_EQ(h.wait_answer().reason, "no session is recording");
  h.control.request({SessionRequest::Kind::kStart, 2, "a", ""});
  ASSERT_TRUE(h.wait_answer().ok);
  h.control.request({SessionRequest::Kind::kStart, 3, "b", ""});
  const SessionAnswer again = h.wait_answer();
  EXPECT_FALSE(again.ok);
  EXPECT_NE(again.reason.find("already recording"), std::string::npos) << again.reason;
}

TEST(RecorderStage, AFolderHoldingOtherFilesIsRefusedAndLeftAsItWas) {
  test::ScratchDir scratch("recorder_stage");
  const std::string taken = scratch.path() + "/taken";
  std::filesystem::create_directories(taken);
  std::ofstream(taken + "/notes.txt") << "not a bundle\n";
  Harness h(test_rig(scratch.path()));
  h.control.request({SessionRequest::Kind::kStart, 1, "", taken});
  const SessionAnswer a = h.wait_answer();
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.reason.find("holds notes.txt"), std::string::npos) << a.reason;
  EXPECT_FALSE(h.recording.load());
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(taken), std::filesystem::directory_iterator()), 1);
}

TEST(RecorderStage, SessionOpenedBeforeTheThreadRunsRecordsFromItsFirstItemAndKeepsItsOwnFiles) {
  test::ScratchDir scratch("recorder_stage");
  const std::string dir = scratch.path() + "/first";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/online_trajectory.tum") << "";  // the pose log, opened before the session
  SessionAnswer opened;
  Harness h(test_rig(scratch.path()), [&](RecorderStage& stage) {
    stage.register_extra_file("online_trajectory.tum");
    opened = stage.start_before_run(dir);
  });
  ASSERT_TRUE(opened.ok) << opened.reason;
  EXPECT_TRUE(h.recording.load());  // an input that starts now records its first item
  EXPECT_TRUE(std::filesystem::exists(dir + "/manifest.json"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/online_trajectory.tum"));
  h.control.request({SessionRequest::Kind::kStop, 2, "", ""});
  EXPECT_TRUE(h.wait_answer().ok);
}

TEST(RecorderStage, InterruptedBundlesAreRecoveredAtStart) {
  test::ScratchDir scratch("recorder_stage");
  const std::string dir = scratch.path() + "/cut";
  {
    Harness h(test_rig(scratch.path()));
    h.control.request({SessionRequest::Kind::kStart, 1, "", dir});
    ASSERT_TRUE(h.wait_answer().ok);
    const can_frame pps = timeserver::encode_ts_frame(timeserver::PpsEvent{1'700'000'000'000'000}, h.rig.time_server.ids);
    ASSERT_TRUE(h.rings.can_to_recorder.try_push(can_item(pps, 1'700'000'000'000'000'000)));
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));  // past one fsync period
    // A SIGKILL: the manifest stays `recording`. Simulated by rewriting it as the writer left it.
    bundle::Manifest m = bundle::read_manifest(dir + "/manifest.json");
    h.control.request({SessionRequest::Kind::kStop, 2, "", ""});
    ASSERT_TRUE(h.wait_answer().ok);
    m.closing_state = bundle::ClosingState::kRecording;
    bundle::write_manifest(dir + "/manifest.json", m);
  }
  const std::vector<std::string> lines = recover_interrupted_bundles(scratch.path());
  ASSERT_EQ(lines.size(), 1U);
  EXPECT_NE(lines[0].find("recovered"), std::string::npos) << lines[0];
  const bundle::Manifest m = bundle::read_manifest(dir + "/manifest.json");
  EXPECT_EQ(m.closing_state, bundle::ClosingState::kRecovered);
  EXPECT_EQ(m.files.at("can.log").records, 1U);
  EXPECT_TRUE(recover_interrupted_bundles(scratch.path()).empty());  // once only
}

}  // namespace
}  // namespace armap::daemon
