// armap-pad as an operator runs it, against dds_fake_daemon (two processes, one network
// namespace: ctest runs this binary through run_in_netns.sh). Each test has a DDS domain of its
// own so no test sees another's daemon.
#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"
#include "child_process.hpp"

namespace armap::test {
namespace {

std::string quoted(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) {
    std::string q = "'";
    for (const char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    s += (s.empty() ? "" : " ") + q + "'";
  }
  return s;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class PadTool : public ::testing::Test {
 protected:
  // A fake daemon on a fresh domain, pinned to the loopback like the pad below.
  void start_daemon(std::vector<std::string> extra = {}, bool pinned = true) {
    std::vector<std::string> argv = {DDS_FAKE_DAEMON_EXE, "--domain", std::to_string(domain_), "--rate-hz", "10"};
    if (pinned) argv.insert(argv.end(), {"--interface", "lo"});
    argv.insert(argv.end(), extra.begin(), extra.end());
    daemon_ = std::make_unique<ChildProcess>(argv, dir_.path("daemon.log"));
    ASSERT_TRUE(daemon_->wait_for_output("ready")) << daemon_->output();
  }

  SplitResult pad(const std::vector<std::string>& args, bool pinned = true) {
    std::vector<std::string> words = {ARMAP_PAD_EXE, "--domain", std::to_string(domain_)};
    if (pinned) words.insert(words.end(), {"--interface", "lo"});
    words.insert(words.end(), args.begin(), args.end());
    return run_command_split(quoted(words), dir_.path());
  }

  std::uint32_t domain_ = next_domain();
  ScratchDir dir_{"armap_pad_tool"};
  std::unique_ptr<ChildProcess> daemon_;

 private:
  static std::uint32_t next_domain() {
    static std::uint32_t domain = 10;
    return domain++;
  }
};

TEST_F(PadTool, VersionHelpAndUsageErrorsFollowThePolicy) {
  const SplitResult version = pad({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("armap-pad ", 0), 0U) << version.out;
  const SplitResult help = pad({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* sub : {"watch", "start", "stop", "capture", "state"}) {
    EXPECT_NE(help.out.find(sub), std::string::npos) << sub << " missing from\n" << help.out;
  }
  EXPECT_EQ(help.out.find("--request-id"), std::string::npos) << "the test option is hidden";
  EXPECT_EQ(pad({"--domain", "231", "state"}).exit_code, 2);
  EXPECT_EQ(pad({"launch"}).exit_code, 2);
  EXPECT_EQ(pad({"capture", "--request-id", "0"}).exit_code, 2);
  EXPECT_EQ(pad({"capture", "--timeout-s", "nan"}).exit_code, 2);
  const SplitResult bad_interface = pad({"--interface", "no such/if", "state"}, false);
  EXPECT_EQ(bad_interface.exit_code, 2);
  EXPECT_NE(bad_interface.err.find("not a network interface name"), std::string::npos) << bad_interface.err;
  // A well-formed name of an interface this host does not have is Cyclone's refusal: a failure.
  const SplitResult missing = pad({"--interface", "nosuch0", "state", "--timeout-s", "1"}, false);
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("dds_create_domain"), std::string::npos) << missing.err;
}

TEST_F(PadTool, StateJsonIsOneDaemonStateSample) {
  start_daemon({"--flag", "DISK_LOW"});
  const SplitResult r = pad({"state", "--json", "--timeout-s", "10"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["tool"], "armap-pad");
  EXPECT_EQ(doc["version"].get<std::string>().rfind("armap-pad ", 0), 0U);
  const nlohmann::json& s = doc["state"];
  EXPECT_EQ(s["rig_name"], "backpack-01");
  EXPECT_GT(s["seq"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(s["session"], "IDLE");
  ASSERT_EQ(s["lidars"].size(), 2U);
  EXPECT_EQ(s["lidars"][0]["id"], "lidar_h");
  EXPECT_EQ(s["lidars"][1]["sync"], "SYNCED");
  EXPECT_EQ(s["imu"]["state"], "MEASURING");
  ASSERT_EQ(s["guidance"].size(), 1U);
  EXPECT_EQ(s["guidance"][0]["flag"], "DISK_LOW");
  EXPECT_FALSE(s["guidance"][0]["reason"].get<std::string>().empty());
}

TEST_F(PadTool, StateWithoutADaemonFailsInTime) {
  const auto t0 = std::chrono::steady_clock::now();
  const SplitResult r = pad({"state", "--json", "--timeout-s", "1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  EXPECT_NE(r.err.find("no state from any rig on DDS domain"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(PadTool, StateOfAnotherRigIsNotThisOne) {
  start_daemon();
  const SplitResult r = pad({"--rig-name", "backpack-02", "state", "--timeout-s", "1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no state from rig backpack-02"), std::string::npos) << r.err;
}

TEST_F(PadTool, CaptureBeforeStartIsRefusedWithTheReason) {
  start_daemon();
  const SplitResult r = pad({"capture"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("capture refused by rig backpack-01: not recording"), std::string::npos) << r.err;
  daemon_->stop();
  EXPECT_EQ(count_of(daemon_->output(), "refused capture"), 1U) << daemon_->output();
}

TEST_F(PadTool, StartThenCaptureThenStopSucceed) {
  start_daemon();
  const SplitResult start = pad({"start", "--name", "walk1"});
  ASSERT_EQ(start.exit_code, 0) << start.err;
  EXPECT_NE(start.out.find("start ok (rig backpack-01"), std::string::npos) << start.out;
  EXPECT_NE(start.out.find("bundle /fake/bundles/walk1"), std::string::npos) << start.out;
  const SplitResult state = pad({"state"});
  EXPECT_NE(state.out.find("session=RECORDING"), std::string::npos) << state.out;
  const SplitResult capture = pad({"capture"});
  ASSERT_EQ(capture.exit_code, 0) << capture.err;
  EXPECT_NE(capture.out.find("capture ok"), std::string::npos) << capture.out;
  EXPECT_NE(capture.out.find("capture 1 at TST"), std::string::npos) << capture.out;
  EXPECT_EQ(count_of(capture.out, " ok\n"), 4U) << "four lenses: " << capture.out;
  const SplitResult stop = pad({"stop"});
  EXPECT_EQ(stop.exit_code, 0) << stop.err;
  EXPECT_EQ(pad({"capture"}).exit_code, 1);  // stopped: not recording again
}

TEST_F(PadTool, TheSameRequestIdTwiceActsOnce) {
  start_daemon();
  ASSERT_EQ(pad({"start"}).exit_code, 0);
  const SplitResult first = pad({"capture", "--request-id", "4242"});
  const SplitResult second = pad({"capture", "--request-id", "4242"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_NE(first.out.find("capture 1 at TST"), std::string::npos) << first.out;
  EXPECT_EQ(second.out, first.out);  // the same answer, capture id, pose and all
  const SplitResult next = pad({"capture"});
  EXPECT_NE(next.out.find("capture 2 at TST"), std::string::npos) << next.out;
  daemon_->stop();
  EXPECT_EQ(count_of(daemon_->output(), "acted capture request 4242"), 1U) << daemon_->output();
  EXPECT_EQ(count_of(daemon_->output(), "acted capture"), 2U) << daemon_->output();
}

TEST_F(PadTool, ACommandWithoutADaemonSaysSo) {
  const SplitResult r = pad({"capture", "--timeout-s", "1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("capture not sent: no daemon on DDS domain"), std::string::npos) << r.err;
}

TEST_F(PadTool, WatchIntoAPipePrintsALinePerState) {
  start_daemon({"--flag", "LIDAR_SILENT"});
  const SplitResult r = pad({"watch", "--duration-s", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 10 Hz for about 2 s, less discovery.
  EXPECT_GE(count_of(r.out, "seq="), 10U) << r.out;
  EXPECT_NE(r.out.find("rig=backpack-01 session=IDLE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lidar_h=754pkt/s,SYNCED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("guidance=LIDAR_SILENT"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\x1b["), std::string::npos) << "no escape codes into a pipe";
}

TEST_F(PadTool, WatchSaysWhenTheDaemonFallsSilent) {
  start_daemon({"--duration-s", "1"});  // publishes for a second, then exits
  const SplitResult r = pad({"watch", "--duration-s", "6"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seq="), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no state for 3 s"), std::string::npos) << r.out;
}

TEST_F(PadTool, CycloneDefaultsFindEachOtherToo) {
  start_daemon({}, false);  // neither side pinned: Cyclone's own choice, the netns's loopback
  const SplitResult r = pad({"state", "--timeout-s", "10"}, false);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("rig=backpack-01"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace armap::test
