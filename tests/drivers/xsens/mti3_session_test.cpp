// The MTi-3 session against the emulator on a real pseudo-terminal (real termios, a symlinked
// device name like udev's /dev/armap-imu): a normal device, one that never answers, one that
// answers with Error, garbage on the line, unplug/replug, a reboot, recorded bytes paced by
// pulses, and silence while measuring.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "armap/xsens/emulator/mti3_emulator.hpp"
#include "armap/xsens/message_ids.hpp"
#include "session_harness.hpp"

namespace armap::xsens {
namespace {

using namespace std::chrono_literals;
using emulator::Mti3Emulator;
using emulator::Mti3EmulatorOptions;
using testing::RecordingSession;
using testing::rig_session_config;
using testing::TempDir;

void expect_contiguous_counters(const std::vector<ImuSample>& samples) {
  for (std::size_t i = 1; i < samples.size(); ++i) {
    ASSERT_EQ(static_cast<std::uint16_t>(samples[i - 1].packet_counter + 1), samples[i].packet_counter) << i;
  }
}

TEST(Mti3Session, NormalDeviceIsConfiguredFromTheRigFileAndStreams) {
  TempDir dir;
  const std::string link = (dir.root() / "armap-imu").string();
  Mti3Emulator emu({.link_path = link, .generate_hz = 100, .full_wait = 2000ms});
  RecordingSession rs(rig_session_config(link));

  ASSERT_TRUE(rs.run_until([&] { return rs.samples.size() >= 50; }, 5s)) << rs.log();
  EXPECT_EQ(rs.session.state(), SessionState::kMeasuring);
  EXPECT_TRUE(rs.of_kind(SessionEventKind::kConfigMismatch).empty()) << rs.log();
  EXPECT_TRUE(rs.of_kind(SessionEventKind::kCommandTimeout).empty()) << rs.log();
  const auto info = rs.of_kind(SessionEventKind::kDeviceInfo);
  ASSERT_EQ(info.size(), 1u) << rs.log();
  EXPECT_EQ(info[0]->text, "device id 0x03880B2A, firmware 1.8.2 build 37 rev 101500");
  EXPECT_EQ(rs.session.device().device_id, 0x03880B2Au);

  // The device holds exactly what the rig file asked for.
  EXPECT_EQ(emu.applied_outputs(), rs.session.config().outputs);
  ASSERT_EQ(emu.sync_settings().size(), 1u);
  EXPECT_EQ(emu.sync_settings()[0].function, sync_function::kSendLatest);
  EXPECT_EQ(emu.sync_settings()[0].line, sync_line::kIn1);
  EXPECT_EQ(emu.sync_settings()[0].polarity, sync_polarity::kRising);

  // States in order, each once.
  std::vector<std::pair<SessionState, SessionState>> transitions;
  for (const auto* e : rs.of_kind(SessionEventKind::kStateChanged)) transitions.emplace_back(e->from, e->to);
  const std::vector<std::pair<SessionState, SessionState>> expected = {
      {SessionState::kClosed, SessionState::kConfiguring}, {SessionState::kConfiguring, SessionState::kMeasuring}};
  EXPECT_EQ(transitions, expected) << rs.log();

  expect_contiguous_counters(rs.samples);
  const ImuSample& s = rs.samples.back();
  EXPECT_EQ(s.tst_us, 0);
  EXPECT_GT(s.host_ns, 0);
  EXPECT_EQ(s.accel_m_s2.z(), static_cast<double>(9.81f));
  EXPECT_EQ(s.gyro_rad_s.z(), static_cast<double>(0.1f));
  EXPECT_NEAR(s.orientation.norm(), 1.0, 1e-6);
  EXPECT_EQ(s.status_word & 0x3u, 0x3u);
  EXPECT_GT(rs.samples.back().sample_time_fine, rs.samples.front().sample_time_fine);

  // Raw measurement bytes are exactly what the device sent from GoToMeasurementAck on.
  const auto sent = emu.measurement_bytes();
  ASSERT_LE(rs.raw.size(), sent.size());
  ASSERT_GT(rs.raw.size(), 0u);
  EXPECT_TRUE(std::equal(rs.raw.begin(), rs.raw.end(), sent.begin()));
  EXPECT_EQ(rs.session.stats().measurement_bytes, rs.raw.size());
  EXPECT_EQ(rs.session.stats().framer_garbage_bytes, 0u);
}

TEST(Mti3Session, DeviceAlreadyMeasuringIsBroughtBackToConfig) {
  TempDir dir;
  const std::string link = (dir.root() / "armap-imu").string();
  // Nobody answered its WakeUp: it measures with the factory outputs (quaternion + counter).
  Mti3Emulator emu({.link_path = link, .generate_hz = 100, .wake_up_window = 0ms, .full_wait = 2000ms});
  ASSERT_TRUE(emu.wait_for([](const Mti3Emulator& e) { return e.messages_sent() >= 10; }, 2s));
  RecordingSession rs(rig_session_config(link));
  ASSERT_TRUE(rs.run_until([&] { return rs.samples.size() >= 20; }, 5s)) << rs.log();
  EXPECT_EQ(emu.applied_outputs(), rs.session.config().outputs);
  EXPECT_EQ(rs.session.stats().opens, 1u);
  expect_contiguous_counters(rs.samples);
}

TEST(Mti3Session, SilentDeviceTimesOutRetriesAndKeepsTrying) {
  TempDir dir;
  const std::string link = (dir.root() / "armap-imu").string();
  Mti3Emulator emu({.link_path = link, .answers = false});
  auto config = rig_session_config(link);
  config.ack_timeout = 100ms;
  config.attempts = 3;
  RecordingSession rs(config);

  ASSERT_TRUE(rs.run_until([&] { return rs.session.stats().opens >= 2; }, 3s)) << rs.log();
  const auto timeouts = rs.of_kind(SessionEventKind::kCommandTimeout);
  ASSERT_GE(timeouts.size(), 2u) << rs.log();
  EXPECT_EQ(timeouts[0]->text, "no answer to GoToConfig (0x30) within 100 ms; sending again (attempt 2 of 3)");
  EXPECT_EQ(timeouts[1]->text, "no answer to GoToConfig (0x30) within 100 ms; sending again (attempt 3 of 3)");
  const auto failed = rs.of_kind(SessionEventKind::kCommandFailed);
  ASSERT_GE(failed.size(), 1u);
  EXPECT_EQ(failed[0]->text, "GoToConfig (0x30): no answer after 3 attempts of 100 ms");
  EXPECT_EQ(failed[0]->mid, mid::kGoToConfig);
  EXPECT_GE(emu.requests(mid::kGoToConfig), 3u);
  EXPECT_TRUE(rs.samples.empty());
}

TEST(Mti3Session, ErrorAnswerIsDecodedAndFailsThatRequest) {
  TempDir dir;
  const std::string link = (dir.root() / "armap-imu").string();
  Mti3Emulator emu({.link_path = link, .error_for_mid = mid::kSetOutputConfiguration, .error_code = 0x21});
  RecordingSession rs(rig_session_config(link));

  ASSERT_TRUE(rs.run_until([&] { return !rs.of_kind(SessionEventKind::kCommandFailed).empty(); }, 3s)) << rs.log();
  const auto errors = rs.of_kind(SessionEventKind::kDeviceError);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0]->error_code, 0x21);
  EXPECT_EQ(errors[0]->mid, mid::kSetOutputConfiguration);
  EXPECT_EQ(errors[0]->text, "device error 0x21 (invalid parameter)");
  EXPECT_EQ(rs.of_kind(SessionEventKind::kCommandFailed)[0]->text,
            "SetOutputConfiguration (0xC0) answered with device error 0x21 (invalid parameter)");
  EXPECT_EQ(rs.session.state(), SessionState::kClosed);
  EXPECT_EQ(rs.session.stats().device_errors, 1u);
  EXPECT_TRUE(rs.raw.empty());
}

TEST(Mti3Session, GarbageBeforeAndAmongAnswersIsSkipped) {
  TempDir dir;
  const std::string link = (dir.root() / "armap-imu").string();
  Mti3Emulator emu({.link_path = link,
                    .garbage_before_answers = 40,
                    .garbage_between_messages = 17,
                    .generate_hz = 100,
                    .seed = 7,
                    .full_wait = 2000ms});
  RecordingSession rs(rig_session_config(link));

  ASSERT_TRUE(rs.run_until([&] { return rs.samples.size() >= 60; }, 5s)) << rs.log();
  expect_contiguous_counters(rs.samples);
  EXPECT_GT(rs.session.stats().framer_garbage_bytes, 40u * 6);
  EXPECT_TRUE(rs.of_kind(SessionEventKind::kConfigMismatch).empty()) << rs.log();
  // Garbage and all, the recorder gets every measurement byte.
  const auto sent = emu.measurement_bytes();
  ASSERT_LE(rs.raw.size(), sent.size());
  EXPECT_TRUE(std::equal(rs.raw.begin(), rs.raw.end(), sent.begin()));
}

TEST(Mti3Session, UnplugAndReplugAreRecoveredWithoutRestartingTheSession) {
  TempDir dir;
  const std::string link = (dir.root() / "armap-imu").string();
  Mti3Emulator emu({.link_path = link, .generate_hz = 100, .full_wait = 2000ms});
  RecordingSession rs(rig_session_config(link));
  ASSERT_TRUE(rs.run_until([&] { return rs.samples.size() >= 20; }, 5s)) << rs.log();

  emu.unplug();
  ASSERT_TRUE(rs.run_until([&] { return rs.session.state() == SessionState::kClosed; }, 2s)) << rs.log();
  const auto gone = rs.of_kind(SessionEventKind::kDisconnected);
  ASSERT_EQ(gone.size(), 1u) << rs.log();
  // Let it fail to reopen the missing name a few times.
  rs.run_until([] { return false; }, 200ms);
  EXPECT_FALSE(rs.of_kind(SessionEventKind::kOpenFailed).empty()) << rs.log();
  EXPECT_NE(rs.of_kind(SessionEventKind::kOpenFailed)[0]->text.find("No such file or directory"), std::string::npos);

  const std::size_t before = rs.samples.size();
  emu.replug();
  ASSERT_TRUE(rs.run_until([&] { return rs.samples.size() >= before + 20; }, 5s)) << rs.log();
  EXPECT_EQ(rs.session.state(), SessionState::kMeasuring);
  EXPECT_EQ(rs.session.stats().opens, 2u);
  EXPECT_EQ(rs.session.stats().disconnects, 1u);
  EXPECT_EQ(emu.applied_outputs(), rs.session.config().outputs);
  expect_contiguous_counters(
      std::vector<ImuSample>(rs.samples.begin() + static_cast<std::ptrdiff_t>(before) + 1, rs.samples.end()));
  // Two configurations, both complete.
  EXPECT_EQ(rs.of_kind(SessionEventKind::kDeviceInfo).size(), 2u);
}

TEST(Mti3Session, RebootWhileMeasuringIsAnsweredAndReconfigured) {
  TempDir dir;
  const std::string link = (dir.root() / "armap-imu").string();
  Mti3Emulator emu({.link_path = link, .generate_hz = 100});
  RecordingSession rs(rig_session_config(link));
  ASSERT_TRUE(rs.run_until([&] { return rs.samples.size() >= 10; }, 5s)) << rs.log();

  emu.reboot();
  ASSERT_TRUE(rs.run_until([&] { return !rs.of_kind(SessionEventKind::kWakeUp).empty(); }, 2s)) << rs.log();
  const std::size_t before = rs.samples.size();
  ASSERT_TRUE(rs.run_until([&] { return rs.samples.size() >= before + 10; }, 5s)) << rs.log();
  EXPECT_GE(emu.requests(mid::kWakeUpAck), 1u);
  EXPECT_EQ(rs.session.stats().opens, 1u);  // the port stayed open
  EXPECT_EQ(rs.of_kind(SessionEventKind::kDeviceInfo).size(), 2u);
}

TEST(Mti3Session, RecordedBytesPacedByPulsesArriveExactly) {
  const char* shared = std::getenv("ARMAP_SHARED_DATA");
  const auto path = std::filesystem::path(shared ? shared : "") / "xsens-mtig710-einride" / "1" / "output.bin";
  if (shared == nullptr || !std::filesystem::exists(path)) GTEST_SKIP() << "real capture absent: " << path;
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};

  TempDir dir;
  const std::string link = (dir.root() / "armap-imu").string();
  Mti3Emulator emu({.link_path = link});
  emu.set_stream(bytes);
  RecordingSession rs(rig_session_config(link));
  ASSERT_TRUE(rs.run_until([&] { return rs.session.state() == SessionState::kMeasuring; }, 3s)) << rs.log();

  // 100 pulses at 100 Hz on an absolute schedule, as the time server's would come.
  std::vector<Mti3Emulator::Clock::time_point> pulses;
  const auto t0 = Mti3Emulator::Clock::now() + 20ms;
  for (int k = 0; k < 100; ++k) pulses.push_back(t0 + k * 10ms);
  emu.schedule_pulses(pulses);
  ASSERT_TRUE(rs.run_until([&] { return rs.raw.size() >= bytes.size(); }, 5s)) << rs.log();
  EXPECT_EQ(rs.raw, bytes);
  EXPECT_EQ(emu.stream_messages_left(), 0u);
  EXPECT_EQ(rs.session.stats().mtdata2.messages, 100u);
  // An MTi-G-710's outputs, not the rig's: every message lacks some, and that is reported.
  EXPECT_EQ(rs.session.stats().incomplete_messages, 100u);
  EXPECT_TRUE(rs.samples.empty());
  const auto bad = rs.of_kind(SessionEventKind::kBadMessage);
  ASSERT_FALSE(bad.empty());
  EXPECT_NE(bad[0]->text.find("lacks rig outputs"), std::string::npos) << bad[0]->text;
  EXPECT_LE(bad.size(), 3u);  // rate-limited to one a second
}

TEST(Mti3Session, SilenceWhileMeasuringIsReportedNotTreatedAsUnplug) {
  TempDir dir;
  const std::string link = (dir.root() / "armap-imu").string();
  Mti3Emulator emu({.link_path = link});  // sends only when pulsed
  auto config = rig_session_config(link);
  config.data_timeout = 200ms;
  RecordingSession rs(config);
  ASSERT_TRUE(rs.run_until([&] { return !rs.of_kind(SessionEventKind::kNoData).empty(); }, 3s)) << rs.log();
  EXPECT_EQ(rs.session.state(), SessionState::kMeasuring);
  emu.pulse();
  ASSERT_TRUE(rs.run_until([&] { return !rs.samples.empty(); }, 2s)) << rs.log();
  EXPECT_EQ(rs.of_kind(SessionEventKind::kDataResumed).size(), 1u);
  EXPECT_EQ(rs.session.stats().opens, 1u);
}

}  // namespace
}  // namespace armap::xsens
