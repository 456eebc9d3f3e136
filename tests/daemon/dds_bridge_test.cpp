// DdsBridge and PadClient against each other in one process (own network namespace): state and
// poses reach the pad, a command is answered once however often it is repeated, commands for
// another rig are ignored, wake() ends the bridge's wait, no daemon and no answer are told apart.
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "armap/daemon/dds/dds_bridge.hpp"
#include "armap/daemon/dds/fields.hpp"
#include "armap/daemon/dds/pad_client.hpp"

namespace armap::daemon::dds {
namespace {

using namespace std::chrono_literals;

std::uint32_t next_domain() {
  static std::uint32_t domain = 60;
  return domain++;
}

// A daemon thread: answers every request with ok and a capture id counting the actions taken.
class AnsweringDaemon {
 public:
  explicit AnsweringDaemon(DdsBridge& bridge) : bridge_(bridge), thread_([this] { loop(); }) {}
  ~AnsweringDaemon() {
    stop_ = true;
    bridge_.wake();
    thread_.join();
  }
  int actions() const { return actions_; }

 private:
  void loop() {
    std::vector<CommandRequest> requests;
    while (!stop_) {
      bridge_.wait_for_commands(5s);
      requests.clear();
      bridge_.take_commands(requests);
      for (const CommandRequest& r : requests) {
        CommandResultData result;
        result.request_id = r.request_id;
        result.kind = r.kind;
        result.ok = true;
        result.capture.capture_id = static_cast<std::uint32_t>(++actions_);
        bridge_.publish_result(result);
      }
    }
  }

  DdsBridge& bridge_;
  std::atomic<bool> stop_{false};
  std::atomic<int> actions_{0};
  std::thread thread_;
};

TEST(DdsBridge, StatePosesAndPreviewsReachThePad) {
  const std::uint32_t domain = next_domain();
  DdsBridge bridge(domain, "", "backpack-01");
  auto state = bridge.new_state();
  state->seq = 12;
  state->session = armap_msg_SESSION_RECORDING;
  bridge.publish_state(*state);  // before the pad exists: transient-local brings it

  PadClient pad(domain, "", "");
  const auto got = pad.wait_for_state(5s);
  ASSERT_TRUE(got);
  EXPECT_EQ(get_string((*got)->rig_name), "backpack-01");
  EXPECT_EQ((*got)->seq, 12U);
  EXPECT_EQ((*got)->session, armap_msg_SESSION_RECORDING);
  EXPECT_EQ(pad.daemons(), 1U);

  // Best effort: only samples written after the pad's readers matched arrive.
  auto pose = bridge.new_pose();
  EXPECT_EQ(pose->orientation[3], 1.0);
  auto preview = bridge.new_preview();
  resize_sequence(preview->xyz, 6, armap_msg_kMaxPreviewFloats)[5] = 2.5F;
  std::vector<Sample<armap_msg_PoseSample>> poses;
  std::vector<Sample<armap_msg_MapPreview>> previews;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while ((poses.empty() || previews.empty()) && std::chrono::steady_clock::now() < deadline) {
    pose->sweep++;
    bridge.publish_pose(*pose);
    preview->seq++;
    bridge.publish_preview(*preview);
    pad.wait_for_data(50ms);
    pad.take_poses(poses);
    pad.take_previews(previews);
  }
  ASSERT_FALSE(poses.empty());
  ASSERT_FALSE(previews.empty());
  EXPECT_EQ(view_sequence(previews.back()->xyz)[5], 2.5F);
}

TEST(DdsBridge, RefusesToPublishAnotherRigsSample) {
  DdsBridge bridge(next_domain(), "", "backpack-01");
  auto state = bridge.new_state();
  set_string(state->rig_name, "backpack-02", "rig");
  EXPECT_THROW(bridge.publish_state(*state), std::invalid_argument);
  EXPECT_THROW(DdsBridge(next_domain(), "", std::string(33, 'r')), std::length_error);
  EXPECT_THROW(DdsBridge(next_domain(), "", ""), std::invalid_argument);
}

TEST(DdsBridge, ARepeatedRequestIsAnsweredAgainWithoutASecondAction) {
  const std::uint32_t domain = next_domain();
  DdsBridge bridge(domain, "", "backpack-01");
  bridge.publish_state(*bridge.new_state());
  AnsweringDaemon daemon(bridge);
  PadClient pad(domain, "", "backpack-01");

  const CommandRequest capture{77, CommandKind::kCapture, ""};
  const CommandOutcome first = pad.request(capture, 10s);
  ASSERT_EQ(first.status, CommandOutcome::Status::kAnswered) << first.detail;
  const CommandOutcome again = pad.request(capture, 10s);
  ASSERT_EQ(again.status, CommandOutcome::Status::kAnswered) << again.detail;
  EXPECT_EQ(first.result->capture.capture_id, 1U);
  EXPECT_EQ(again.result->capture.capture_id, 1U);  // the first answer, not a second capture
  EXPECT_EQ(daemon.actions(), 1);
  const CommandOutcome other = pad.request({78, CommandKind::kCapture, ""}, 10s);
  ASSERT_EQ(other.status, CommandOutcome::Status::kAnswered) << other.detail;
  EXPECT_EQ(other.result->capture.capture_id, 2U);
  EXPECT_EQ(daemon.actions(), 2);
  // A fresh id is made for a request without one.
  const CommandOutcome fresh = pad.request({0, CommandKind::kStopSession, ""}, 10s);
  ASSERT_EQ(fresh.status, CommandOutcome::Status::kAnswered) << fresh.detail;
  EXPECT_NE(fresh.result->request_id, 0U);
  EXPECT_EQ(daemon.actions(), 3);
}

TEST(DdsBridge, CommandsForAnotherRigAreIgnored) {
  const std::uint32_t domain = next_domain();
  DdsBridge bridge(domain, "", "backpack-01");
  bridge.publish_state(*bridge.new_state());
  // A pad of another rig: its command reaches this bridge, which must not act on it.
  DdsBridge other_rig(domain, "", "backpack-02");
  other_rig.publish_state(*other_rig.new_state());
  PadClient pad(domain, "", "backpack-02");
  std::atomic<bool> stop{false};
  std::thread answer_other([&] {
    std::vector<CommandRequest> requests;
    while (!stop) {
      other_rig.wait_for_commands(100ms);
      requests.clear();
      other_rig.take_commands(requests);
      for (const auto& r : requests) other_rig.publish_result({r.request_id, r.kind, true, "rig 2", {}, ""});
    }
  });
  const CommandOutcome outcome = pad.request({5, CommandKind::kCapture, ""}, 10s);
  stop = true;
  answer_other.join();
  ASSERT_EQ(outcome.status, CommandOutcome::Status::kAnswered) << outcome.detail;
  EXPECT_EQ(outcome.result->reason, "rig 2");
  std::vector<CommandRequest> mine;
  bridge.wait_for_commands(200ms);
  EXPECT_EQ(bridge.take_commands(mine), 0U);
}

TEST(DdsBridge, WakeEndsTheWaitAtOnce) {
  DdsBridge bridge(next_domain(), "", "backpack-01");
  std::thread waker([&bridge] {
    std::this_thread::sleep_for(50ms);
    bridge.wake();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(bridge.wait_for_commands(10s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
  waker.join();
  // Consumed: the next wait sleeps its full timeout.
  EXPECT_FALSE(bridge.wait_for_commands(100ms));
}

TEST(DdsBridge, PadTellsNoDaemonFromNoAnswer) {
  const std::uint32_t domain = next_domain();
  {
    PadClient pad(domain, "", "");
    const CommandOutcome none = pad.request({1, CommandKind::kCapture, ""}, 500ms);
    EXPECT_EQ(none.status, CommandOutcome::Status::kNoDaemon);
    EXPECT_NE(none.detail.find("no daemon on DDS domain"), std::string::npos) << none.detail;
  }
  // A daemon that publishes its state and takes commands but never answers.
  DdsBridge mute(domain, "", "backpack-01");
  mute.publish_state(*mute.new_state());
  PadClient pad(domain, "", "");
  const auto t0 = std::chrono::steady_clock::now();
  const CommandOutcome silent = pad.request({2, CommandKind::kCapture, ""}, 2500ms);
  EXPECT_EQ(silent.status, CommandOutcome::Status::kTimedOut);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 2400ms);
  // Resent every second: 3 sends in 2.5 s (2 if discovery took over half a second).
  const std::size_t at = silent.detail.find("sent ");
  ASSERT_NE(at, std::string::npos) << silent.detail;
  const int sends = std::stoi(silent.detail.substr(at + 5));
  EXPECT_GE(sends, 2) << silent.detail;
  EXPECT_LE(sends, 3) << silent.detail;
  std::vector<CommandRequest> taken;
  mute.take_commands(taken);
  EXPECT_EQ(taken.size(), 1U);  // several sends, one request
}

TEST(DdsBridge, ACommandWithoutARigNameIsRefusedWhenSeveralDaemonsAreUp) {
  const std::uint32_t domain = next_domain();
  DdsBridge a(domain, "", "rig-a");
  DdsBridge b(domain, "", "rig-b");
  a.publish_state(*a.new_state());
  b.publish_state(*b.new_state());
  PadClient pad(domain, "", "");
  ASSERT_TRUE(pad.wait_for_state(5s));
  std::vector<Sample<armap_msg_DaemonState>> more;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (pad.daemons() < 2 && std::chrono::steady_clock::now() < deadline) {
    pad.wait_for_data(50ms);
    pad.take_states(more);
  }
  try {
    pad.request({3, CommandKind::kStartSession, ""}, 2s);
    ADD_FAILURE() << "a command went to one of two daemons, chosen by chance";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("several daemons"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armap::daemon::dds
