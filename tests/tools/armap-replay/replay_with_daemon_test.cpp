// armap-replay --with-daemon against fake_armapd (armapd's contract): the whole run at 1x and 4x
// ends with every stream's comparison printed and exit 0; a datagram the daemon did not record,
// a daemon that dies, fails or never configures the IMU, each say so; the camera role stages the
// bundle's images for the daemon's own capture; addresses not here make a namespace of the
// replayer's own, and where none may be made the replay moves to the loopback.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "replay_tool_test.hpp"

namespace armap::test {
namespace {

namespace fs = std::filesystem;

class ReplayWithDaemon : public ReplaySuite {};

TEST_F(ReplayWithDaemon, AtOneXEverythingSentIsInTheDaemonsRecording) {
  const std::string rec = dir_->path("rec-1x");
  const SplitResult r = with_fake_daemon(bundle_, rec, {"--speed", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (const char* line : {"recording  lidar_h/msop", "lidar_h/difop", "lidar_t/msop", "lidar_t/difop", "imu ", "can "}) {
    EXPECT_TRUE(contains(r.out, line)) << line << " in:\n" << r.out;
  }
  EXPECT_FALSE(contains(r.out, "MISSING")) << r.out;
  EXPECT_TRUE(contains(r.out, "exited with status 0 (STOPPING=1 seen)")) << r.out;
  EXPECT_TRUE(contains(r.out, "played at 1x in ")) << r.out;
  EXPECT_TRUE(contains(r.out, "network    current-namespace")) << r.out;
  const bundle::Manifest played = manifest_of(bundle_), recorded = manifest_of(rec);
  EXPECT_EQ(recorded.closing_state, bundle::ClosingState::kClean);
  EXPECT_EQ(recorded.files.at(bundle::kLidarPcap).records, played.files.at(bundle::kLidarPcap).records);
  EXPECT_EQ(recorded.files.at(bundle::kImuXbus).bytes, played.files.at(bundle::kImuXbus).bytes);
}

TEST_F(ReplayWithDaemon, AtFourXTheJsonHasEveryStreamAndTheScheduleKeptUp) {
  const std::string rec = dir_->path("rec-4x");
  // The daemon takes a capture: the simulated bundle has no images, so its lenses fail.
  const SplitResult r = with_fake_daemon(bundle_, rec, {"--speed", "4", "--json", "--daemon-arg=--capture-after=1"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tool"], "armap-replay");
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["speed"], "4x");
  EXPECT_NEAR(j["wall_s"].get<double>(), j["recorded_s"].get<double>() / 4, 0.3);
  EXPECT_TRUE(j["recording"]["ok"].get<bool>());
  ASSERT_EQ(j["recording"]["streams"].size(), 6u);
  for (const nlohmann::json& s : j["recording"]["streams"]) {
    EXPECT_EQ(s["found"], s["sent"]) << s.dump();
    EXPECT_GT(s["sent"].get<std::uint64_t>(), 0u) << s.dump();
  }
  const bundle::Manifest played = manifest_of(bundle_);
  EXPECT_EQ(j["lidars"][0]["datagrams"].get<std::uint64_t>() + j["lidars"][1]["datagrams"].get<std::uint64_t>(),
            played.files.at(bundle::kLidarPcap).records);
  EXPECT_EQ(j["imu"]["messages"], played.files.at(bundle::kImuXbus).records);
  EXPECT_TRUE(j["imu"]["configured"].get<bool>());
  EXPECT_EQ(j["camera"]["triggers"], 1);
  EXPECT_EQ(j["camera"]["answered"], 1);
  EXPECT_EQ(j["camera"]["images_staged"], 0);
  EXPECT_GT(j["lateness"]["all"]["sends"].get<std::uint64_t>(), 1000u);
  EXPECT_LT(j["lateness"]["all"]["p50_ms"].get<double>(), 5.0) << "a loaded machine, but not that loaded";
  const bundle::CapturesLog captures = bundle::read_captures_log(rec + "/" + bundle::kCapturesJsonl);
  ASSERT_EQ(captures.captures.size(), 1u);
  EXPECT_EQ(captures.captures[0].status, CaptureStatus::kLensFailed) << "no images: the daemon's lenses fail";
}

// Faults from a file: each listed with when it began and ended and what it did; the daemon's
// recording is checked against what was really sent (fewer datagrams, the IMU's extra bytes).
TEST_F(ReplayWithDaemon, FaultsFromAFileAreInjectedReportedAndTheRecordingCheckedAgainstWhatWasSent) {
  const std::string faults = dir_->path("faults.txt");
  write_text(faults, "# a bad minute\nlidar_loss@1:for=1,lidar=lidar_t  # the cable\nimu_garbage@2:bytes=100\n");
  const std::string rec = dir_->path("rec-faults");
  const std::string sent = dir_->path("sent");
  const SplitResult r = with_fake_daemon(bundle_, rec, {"--speed", "4", "--json", "--faults", faults, "--sent-log", sent});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["faults"].size(), 2u) << j["faults"].dump();
  EXPECT_EQ(j["faults"][0]["kind"], "lidar_loss");
  EXPECT_TRUE(j["faults"][0]["began"].get<bool>() && j["faults"][0]["ended"].get<bool>());
  EXPECT_DOUBLE_EQ(j["faults"][0]["began_recorded_s"].get<double>(), 1.0);
  EXPECT_GT(j["faults"][0]["items"].get<std::uint64_t>(), 100u);
  EXPECT_GT(j["faults"][0]["ended_host_ns"].get<std::int64_t>(), j["faults"][0]["began_host_ns"].get<std::int64_t>());
  EXPECT_EQ(j["faults"][1]["effect"], "100 bytes of noise written on the line");
  EXPECT_EQ(j["faults_effect"]["lidar_datagrams_dropped"], j["faults"][0]["items"]);
  EXPECT_TRUE(j["recording"]["ok"].get<bool>()) << j["recording"].dump();
  for (const nlohmann::json& s : j["recording"]["streams"]) {
    EXPECT_EQ(s["found"], s["sent"]) << s.dump();
  }
  const bundle::Manifest played = manifest_of(bundle_), recorded = manifest_of(rec);
  EXPECT_EQ(recorded.files.at(bundle::kLidarPcap).records + j["faults"][0]["items"].get<std::uint64_t>(),
            played.files.at(bundle::kLidarPcap).records);
  for (const char* f : {"sent-lidar.pcap", "sent-can.log", "sent-imu.xbus"}) {
    EXPECT_TRUE(fs::exists(fs::path(sent) / f)) << f;
  }
  EXPECT_EQ(fs::file_size(fs::path(sent) / "sent-imu.xbus"), recorded.files.at(bundle::kImuXbus).bytes);
}

TEST_F(ReplayWithDaemon, AFaultFileWithAnErrorIsAUsageErrorNamingItsLine) {
  const std::string faults = dir_->path("bad-faults.txt");
  write_text(faults, "lidar_loss@1\nlidar_loss@2:burst=0\n");
  const SplitResult r = with_fake_daemon(bundle_, dir_->path("rec-bad"), {"--faults", faults});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, faults + ":2: fault `lidar_loss@2:burst=0`: `burst` must be a number in [1, ")) << r.err;
  const SplitResult lidar = with_fake_daemon(bundle_, dir_->path("rec-bad2"), {"--fault", "lidar_silent@1:lidar=top"});
  EXPECT_EQ(lidar.exit_code, 1) << lidar.err;
  EXPECT_TRUE(contains(lidar.err, "no lidar `top` (it has lidar_h, lidar_t)")) << lidar.err;
}

TEST_F(ReplayWithDaemon, ADatagramTheDaemonDidNotRecordFailsTheRunNamingIt) {
  const std::string rec = dir_->path("rec-drop");
  const SplitResult r = with_fake_daemon(bundle_, rec, {"--speed", "4", "--daemon-arg=--drop-datagram=5"});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "datagrams recorded, MISSING 1\n")) << r.out;
  EXPECT_TRUE(contains(r.err, "not everything sent was recorded: lidar_")) << r.err;
  EXPECT_TRUE(contains(r.err, ": datagram ")) << r.err;
  EXPECT_TRUE(contains(r.err, "is not in " + rec + "/lidar.pcap")) << r.err;
}

TEST_F(ReplayWithDaemon, ADaemonThatFailsIsAFailedRun) {
  const SplitResult dies = with_fake_daemon(bundle_, dir_->path("rec-dies"), {"--daemon-arg=--die-before-ready"});
  EXPECT_EQ(dies.exit_code, 1);
  EXPECT_TRUE(contains(dies.err, "fake_armapd exited with status 4 before it said READY=1")) << dies.err;

  const SplitResult fails = with_fake_daemon(bundle_, dir_->path("rec-fails"), {"--speed", "4", "--daemon-arg=--exit-status=3"});
  EXPECT_EQ(fails.exit_code, 1);
  EXPECT_TRUE(contains(fails.err, "fake_armapd exited with status 3")) << fails.err;
  EXPECT_FALSE(contains(fails.out, "MISSING")) << "the recording itself is complete:\n" << fails.out;

  const SplitResult missing =
      replay({bundle_, "--with-daemon", "--record", dir_->path("rec-none"), "--daemon", "/no/such/armapd", "--quiet"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(contains(missing.err, "cannot run /no/such/armapd")) << missing.err;
}

TEST_F(ReplayWithDaemon, ADaemonThatNeverConfiguresTheImuStillGetsTheLidarsAndCan) {
  const std::string rec = dir_->path("rec-no-imu");
  const SplitResult r = with_fake_daemon(bundle_, rec, {"--speed", "4", "--imu-timeout", "1", "--daemon-arg=--no-imu"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "the daemon never configured the IMU")) << r.err;
  EXPECT_TRUE(contains(r.out, "imu        not configured by the daemon")) << r.out;
  EXPECT_TRUE(contains(r.out, "no IMU message was sent")) << r.out;
  EXPECT_FALSE(contains(r.out, "MISSING")) << r.out;
}

TEST_F(ReplayWithDaemon, TheDaemonsCaptureGetsTheBundlesImages) {
  const std::string bundle = bundle_with_images(bundle_, dir_->path("with-images"));
  const std::string rec = dir_->path("rec-images");
  const SplitResult r = with_fake_daemon(bundle, rec, {"--speed", "4", "--daemon-arg=--capture-after=1"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "camera     1 triggers, 1 answered, 4 images staged (captures 1)")) << r.out;
  const bundle::CapturesLog got = bundle::read_captures_log(rec + "/" + bundle::kCapturesJsonl);
  ASSERT_EQ(got.captures.size(), 1u);
  EXPECT_EQ(got.captures[0].status, CaptureStatus::kOk);
  const bundle::CapturesLog played = bundle::read_captures_log(bundle + "/" + bundle::kCapturesJsonl);
  ASSERT_EQ(got.captures[0].files.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(read_text(rec + "/" + got.captures[0].files[static_cast<std::size_t>(k)]),
              read_text(bundle + "/" + played.captures[0].files[static_cast<std::size_t>(k)]))
        << "lens " << k;
  }
}

TEST_F(ReplayWithDaemon, AddressesNotHereGetANamespaceOfTheReplayersOwn) {
  const std::string rig = rig_elsewhere(bundle_, dir_->path("rig-10-77.yaml"));
  const SplitResult r = with_fake_daemon(bundle_, dir_->path("rec-ns"), {"--rig", rig, "--speed", "4", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "private network namespace with 10.77.0.1, 10.77.0.2, 10.77.0.10 on its lo")) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["network"], "own-namespace");
  EXPECT_EQ(j["lidars"][0]["src"], "10.77.0.1");
  EXPECT_TRUE(j["recording"]["ok"].get<bool>());
}

TEST_F(ReplayWithDaemon, WhereNoNamespaceMayBeMadeTheReplayMovesToTheLoopback) {
  if (!have_tool("setpriv")) GTEST_SKIP() << "setpriv (util-linux) is not installed";
  const std::string rig = rig_elsewhere(bundle_, dir_->path("rig-10-77-eperm.yaml"));
  // Without CAP_SYS_ADMIN, unshare(CLONE_NEWNET) is refused with EPERM.
  const std::string rec = dir_->path("rec-eperm");
  const SplitResult r = run_command_split(
      "setpriv --bounding-set -sys_admin " +
          shell_words({ARMAP_REPLAY_EXE, bundle_, "--with-daemon", "--record", rec, "--daemon", FAKE_ARMAPD_EXE,
                       "--rig", rig, "--speed", "4", "--json", "--quiet"}),
      dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "no network namespace can be made here (unshare(CLONE_NEWNET): Operation not permitted)"))
      << r.err;
  EXPECT_TRUE(contains(r.err, "replaying onto the loopback instead (lidar_h 127.0.1.1, lidar_t 127.0.1.2, host 127.0.0.1)"))
      << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["network"], "loopback-rig");
  EXPECT_TRUE(j["recording"]["ok"].get<bool>());
  const config::RigConfig recorded =
      config::parse_rig_config(manifest_of(rec).rig_yaml, "the daemon's rig in its manifest");
  EXPECT_EQ(recorded.lidars[1].lidar_ip, "127.0.1.2") << "the daemon ran with the loopback rig written for it";
}

TEST_F(ReplayWithDaemon, ABundleCutOffMidRecordReplaysToItsLastCompleteRecordAndSaysWhatWasDropped) {
  const fs::path cut = copy_bundle(bundle_, dir_->path("cut"));
  fs::resize_file(cut / "lidar.pcap", fs::file_size(cut / "lidar.pcap") - 500);  // into the last record
  const std::string rec = dir_->path("rec-cut");
  const SplitResult r = with_fake_daemon(cut.string(), rec, {"--speed", "4"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "dropped    lidar.pcap: ")) << r.out;
  EXPECT_TRUE(contains(r.out, "after the last complete record dropped")) << r.out;
  EXPECT_EQ(manifest_of(rec).files.at(bundle::kLidarPcap).records, manifest_of(bundle_).files.at(bundle::kLidarPcap).records - 1);
}

}  // namespace
}  // namespace armap::test
