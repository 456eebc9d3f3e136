// armap-replay into a daemon that already runs (fake_armapd started here, as a user would start
// armapd), its refusals (addresses that are not here, a missing bundle) and its usage errors.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "replay_tool_test.hpp"

namespace armap::test {
namespace {

namespace fs = std::filesystem;

class ReplayCli : public ReplaySuite {};

// The daemon's rig for a desk: the bundle's addresses, the IMU at a pty link in `dir`, the time
// server on UNIX sockets, the camera reading a folder.
std::string desk_rig(const std::string& bundle, const std::string& dir) {
  config::RigConfig rig = config::parse_rig_config(bundle::read_manifest(bundle + "/manifest.json").rig_yaml, "manifest");
  rig.imu.device = dir + "/armap-imu";
  rig.time_server.transport = config::CanTransportKind::kUnix;
  rig.time_server.unix_address = "@armap-cli-test-can";
  rig.time_server.unix_peer_address = "@armap-cli-test-ts";
  rig.camera.backend = config::CameraBackendKind::kDirectory;
  rig.camera.directory = dir + "/stage";
  fs::create_directories(rig.camera.directory);
  write_text(dir + "/rig.yaml", config::emit_rig_yaml(rig));
  return dir + "/rig.yaml";
}

TEST_F(ReplayCli, IntoARunningDaemonEveryStreamIsPlayed) {
  const std::string dir = dir_->path("desk");
  fs::create_directories(dir);
  const std::string rig = desk_rig(bundle_, dir);
  const pid_t daemon = ::fork();
  ASSERT_GE(daemon, 0);
  if (daemon == 0) {
    ::execl(FAKE_ARMAPD_EXE, FAKE_ARMAPD_EXE, "--rig", rig.c_str(), "--record", (dir + "/rec").c_str(), "--log-level",
            "quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const SplitResult r = replay({bundle_, "--rig", rig, "--speed", "4", "--json", "--quiet"});
  ::kill(daemon, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(daemon, &status, 0), daemon);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["network"], "current-namespace");
  EXPECT_FALSE(j.contains("recording")) << "only --with-daemon checks a recording";
  EXPECT_FALSE(j.contains("daemon"));
  const bundle::Manifest played = manifest_of(bundle_), recorded = manifest_of(dir + "/rec");
  EXPECT_EQ(j["lidars"][0]["src"], "192.168.1.200");
  EXPECT_EQ(j["lidars"][0]["dst"], "192.168.1.102");
  EXPECT_EQ(recorded.files.at(bundle::kLidarPcap).records, played.files.at(bundle::kLidarPcap).records);
  EXPECT_EQ(j["imu"]["messages"], played.files.at(bundle::kImuXbus).records);
  EXPECT_EQ(recorded.files.at(bundle::kImuXbus).bytes, played.files.at(bundle::kImuXbus).bytes);
  const std::uint64_t host_frames = j["can"]["host_frames_skipped"].get<std::uint64_t>();
  const std::uint64_t recorded_fired = j["can"]["recorded_fired_skipped"].get<std::uint64_t>();
  EXPECT_EQ(j["can"]["frames"].get<std::uint64_t>() + host_frames + recorded_fired,
            played.files.at(bundle::kCanLog).records);
  EXPECT_EQ(recorded_fired, host_frames) << "every recorded trigger was answered by one TS_CAM_FIRED";
  EXPECT_EQ(j["can"]["captures_due"], 0) << "nobody plays the operator without --press-captures";
  EXPECT_EQ(recorded.files.at(bundle::kCanLog).records, j["can"]["frames"].get<std::uint64_t>());
}

TEST_F(ReplayCli, AddressesThatAreNotHereAreRefusedWithWhatToDo) {
  const std::string rig = rig_elsewhere(bundle_, dir_->path("rig-elsewhere.yaml"));
  const SplitResult r = replay({bundle_, "--rig", rig, "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  for (const char* words : {"refused: the rig's addresses 10.77.0.1, 10.77.0.2, 10.77.0.10 are not assigned to any "
                            "interface of this network namespace",
                            "unshare -n", "--loopback-rig"}) {
    EXPECT_TRUE(contains(r.err, words)) << words << " in: " << r.err;
  }
  EXPECT_FALSE(contains(r.out, "datagrams")) << "nothing was sent:\n" << r.out;
}

TEST_F(ReplayCli, TheLoopbackRigIsWrittenForTheDaemon) {
  const std::string out = dir_->path("loopback.yaml");
  const SplitResult r = replay({bundle_, "--loopback-rig", "--emit-rig", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const config::RigConfig rig = config::load_rig_config(out);
  EXPECT_EQ(rig.lidars[0].lidar_ip, "127.0.1.1");
  EXPECT_EQ(rig.lidars[1].host_ip, "127.0.0.1");
}

TEST_F(ReplayCli, AMissingBundleIsAFailureNamingIt) {
  const std::string missing = dir_->path("no-such-bundle");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{missing, "--quiet"},
        {missing, "--with-daemon", "--record", dir_->path("rec-missing"), "--daemon", FAKE_ARMAPD_EXE, "--quiet"}}) {
    const SplitResult r = replay(args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "armap-replay: " + missing + ": no such bundle folder")) << r.err;
  }
}

TEST_F(ReplayCli, BadArgumentsAreUsageErrors) {
  fs::create_directories(dir_->path("full"));
  write_text(dir_->path("full/x"), "x");
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {bundle_, "--speed", "0"},
           {bundle_, "--speed", "101"},
           {bundle_, "--speed", "-2"},
           {bundle_, "--speed", "nan"},
           {bundle_, "--speed", "fast"},
           {bundle_, "--record", dir_->path("r")},
           {bundle_, "--with-daemon"},
           {bundle_, "--daemon", FAKE_ARMAPD_EXE},
           {bundle_, "--with-daemon", "--record", dir_->path("full")},
           {bundle_, "--with-daemon", "--record", dir_->path("r2"), "--emit-rig", dir_->path("x.yaml")},
           {bundle_, "--imu-timeout", "-1"},
       }) {
    const SplitResult r = replay(args);
    EXPECT_EQ(r.exit_code, 2) << shell_words(args) << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "armap-replay: ")) << r.err;
  }
  const SplitResult speed = replay({bundle_, "--speed", "101"});
  EXPECT_TRUE(contains(speed.err, "0 < x <= 100")) << speed.err;
  const SplitResult full = replay({bundle_, "--with-daemon", "--record", dir_->path("full")});
  EXPECT_TRUE(contains(full.err, "must not exist or be an empty folder")) << full.err;
}

}  // namespace
}  // namespace armap::test
