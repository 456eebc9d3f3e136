// The Cyclone wrapper against Cyclone itself, writer and reader in one process (run in a
// network namespace of its own: run_in_netns.sh): the state's late joiner, keep-last, the
// command queue's bound, wait sets, interface pinning, and errors as DdsError.
#include <chrono>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "armap/daemon/dds/dds_error.hpp"
#include "armap/daemon/dds/fields.hpp"
#include "armap/daemon/dds/participant.hpp"
#include "armap/daemon/dds/qos.hpp"
#include "armap/daemon/dds/reader.hpp"
#include "armap/daemon/dds/topics.hpp"
#include "armap/daemon/dds/wait_set.hpp"
#include "armap/daemon/dds/writer.hpp"

namespace armap::daemon::dds {
namespace {

using namespace std::chrono_literals;

// One domain per test so the tests of this binary never see each other's samples.
std::uint32_t next_domain() {
  static std::uint32_t domain = 40;
  return domain++;
}

Sample<armap_msg_DaemonState> state(const char* rig, std::uint64_t seq) {
  Sample<armap_msg_DaemonState> s;
  set_string(s->rig_name, rig, "rig");
  s->seq = seq;
  const auto lidars = resize_sequence(s->lidars, 2, armap_msg_kMaxLidars);
  set_string(lidars[0].id, "lidar_h", "id");
  set_string(lidars[1].id, "lidar_t", "id");
  return s;
}

// Takes from reader until `count` samples arrived or the timeout passed.
template <Message T>
std::vector<Sample<T>> take_until(Reader<T>& reader, std::size_t count, std::chrono::milliseconds timeout = 5s) {
  std::vector<Sample<T>> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (out.size() < count && std::chrono::steady_clock::now() < deadline) {
    reader.wait_for_data(50ms);
    reader.take(out);
  }
  return out;
}

TEST(DdsWrapper, LateJoiningStateReaderGetsTheLatestSampleOfEachRig) {
  Participant daemon(next_domain());
  Participant pad(daemon.domain_id());
  Writer<armap_msg_DaemonState> writer(Topic<armap_msg_DaemonState>(daemon, kStateTopic), state_qos());
  for (std::uint64_t seq = 1; seq <= 5; ++seq) writer.write(*state("rig-a", seq));
  writer.write(*state("rig-b", 100));
  writer.write(*state("rig-b", 101));

  // Created after every write: only transient-local durability can bring it anything.
  Reader<armap_msg_DaemonState> reader(Topic<armap_msg_DaemonState>(pad, kStateTopic), state_qos());
  std::vector<Sample<armap_msg_DaemonState>> got = take_until(reader, 2);
  // Nothing older follows (keep-last 1 per rig).
  std::this_thread::sleep_for(200ms);
  reader.take(got);
  ASSERT_EQ(got.size(), 2U);
  std::map<std::string, std::uint64_t> seq_of;
  for (const auto& s : got) seq_of[std::string(get_string(s->rig_name))] = s->seq;
  EXPECT_EQ(seq_of["rig-a"], 5U);
  EXPECT_EQ(seq_of["rig-b"], 101U);
  // The sequence came through with its elements.
  ASSERT_EQ(view_sequence(got[0]->lidars).size(), 2U);
  EXPECT_EQ(get_string(view_sequence(got[0]->lidars)[1].id), "lidar_t");
}

TEST(DdsWrapper, KeepLastKeepsTheNewestDepthSamples) {
  Participant p(next_domain());
  Topic<armap_msg_PoseSample> topic(p, kPoseTopic);
  Reader<armap_msg_PoseSample> reader(topic, stream_qos(4));
  Writer<armap_msg_PoseSample> writer(topic, stream_qos(4));
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  Sample<armap_msg_PoseSample> pose;
  set_string(pose->rig_name, "rig-a", "rig");
  for (std::uint64_t sweep = 1; sweep <= 50; ++sweep) {
    pose->sweep = sweep;
    writer.write(*pose);
  }
  std::this_thread::sleep_for(300ms);  // all delivered (same process), none taken yet
  std::vector<Sample<armap_msg_PoseSample>> got;
  reader.take(got, 64);
  ASSERT_EQ(got.size(), 4U);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i]->sweep, 47U + i);
}

TEST(DdsWrapper, CommandsAreQueuedWithoutLossUpToTheLimit) {
  Participant p(next_domain());
  Topic<armap_msg_Command> topic(p, kCommandTopic);
  Reader<armap_msg_Command> reader(topic, command_qos());
  Writer<armap_msg_Command> writer(topic, command_qos());
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  Sample<armap_msg_Command> c;
  set_string(c->rig_name, "rig-a", "rig");
  for (std::uint64_t id = 1; id <= kCommandQueueLimit; ++id) {
    c->request_id = id;
    writer.write(*c);
  }
  std::vector<Sample<armap_msg_Command>> got = take_until(reader, kCommandQueueLimit);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kCommandQueueLimit));  // keep-last would have lost some
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i]->request_id, i + 1);
}

TEST(DdsWrapper, AFullCommandQueueMakesTheWriteFailInsteadOfDroppingTheOldest) {
  Participant p(next_domain());
  Topic<armap_msg_Command> topic(p, kCommandTopic);
  Reader<armap_msg_Command> reader(topic, command_qos());  // never takes
  Writer<armap_msg_Command> writer(topic, command_qos());
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  Sample<armap_msg_Command> c;
  set_string(c->rig_name, "rig-a", "rig");
  bool failed = false;
  std::string message;
  for (std::uint64_t id = 1; id <= 4 * kCommandQueueLimit && !failed; ++id) {
    c->request_id = id;
    try {
      writer.write(*c);
    } catch (const DdsError& e) {
      failed = true;
      message = e.what();
    }
  }
  ASSERT_TRUE(failed) << "a reader that never takes held more than its resource limit";
  EXPECT_NE(message.find("dds_write(armap/command)"), std::string::npos) << message;
  std::vector<Sample<armap_msg_Command>> got;
  while (reader.take(got, 64) > 0) {
  }
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.front()->request_id, 1U);  // the oldest is still there
}

TEST(DdsWrapper, ErrorsNameTheCallTheSubjectAndCycloneText) {
  Participant p(next_domain());
  // A sequence longer than the IDL's bound is refused by Cyclone's serializer.
  Writer<armap_msg_DaemonState> writer(Topic<armap_msg_DaemonState>(p, kStateTopic), state_qos());
  Sample<armap_msg_DaemonState> s = state("rig-a", 1);
  const auto lidars = resize_sequence(s->lidars, 2, armap_msg_kMaxLidars);
  static_cast<void>(lidars);
  // Lie about the length, past both the buffer's size and the bound: what the helpers refuse.
  armap_msg_LidarHealth many[armap_msg_kMaxLidars + 1] = {};
  auto* const buffer = s->lidars._buffer;
  s->lidars._buffer = many;
  s->lidars._length = armap_msg_kMaxLidars + 1;
  s->lidars._release = false;
  try {
    writer.write(*s);
    ADD_FAILURE() << "a sequence beyond its bound was written";
  } catch (const DdsError& e) {
    EXPECT_EQ(e.call(), "dds_write");
    EXPECT_LT(e.code(), 0);
    const std::string what = e.what();
    EXPECT_NE(what.find("dds_write(armap/state): "), std::string::npos) << what;
    EXPECT_NE(what.find(dds_strretcode(e.code())), std::string::npos) << what;
  }
  s->lidars._buffer = buffer;
  s->lidars._length = 2;
  s->lidars._release = true;

  // A topic name Cyclone refuses.
  try {
    Topic<armap_msg_PoseSample> bad(p, "no spaces allowed");
    ADD_FAILURE() << "Cyclone accepted a topic name with spaces";
  } catch (const DdsError& e) {
    EXPECT_EQ(e.call(), "dds_create_topic");
    EXPECT_NE(std::string(e.what()).find("no spaces allowed"), std::string::npos) << e.what();
  }
}

TEST(DdsWrapper, ParticipantRefusesBadDomainsAndInterfacesBeforeCyclone) {
  EXPECT_THROW(Participant(kMaxDomainId + 1), std::invalid_argument);
  EXPECT_THROW(Participant(next_domain(), "lo\"/><Evil/"), std::invalid_argument);
  EXPECT_THROW(Participant(next_domain(), "an-interface-name-too-long"), std::invalid_argument);
}

TEST(DdsWrapper, LoopbackConfigPinsTheInterfaceWithUnicastDiscovery) {
  const std::string xml = cyclone_config("lo");
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos) << xml;
  const std::string wlan = cyclone_config("wlan0");
  EXPECT_NE(wlan.find("<NetworkInterface name=\"wlan0\"/>"), std::string::npos) << wlan;
  EXPECT_EQ(wlan.find("Peer"), std::string::npos) << "a real interface discovers by multicast: " << wlan;
}

TEST(DdsWrapper, PinnedToLoopbackAWriterAndAReaderMeet) {
  Participant p(next_domain(), "lo");
  Topic<armap_msg_DaemonState> topic(p, kStateTopic);
  Writer<armap_msg_DaemonState> writer(topic, state_qos());
  writer.write(*state("rig-a", 9));
  Reader<armap_msg_DaemonState> reader(topic, state_qos());
  const auto got = take_until(reader, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0]->seq, 9U);
  // The domain is configured once per process: a second pinned participant says why it cannot be.
  try {
    Participant again(p.domain_id(), "lo");
    ADD_FAILURE() << "a second configuration of one domain was accepted";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("share its Participant"), std::string::npos) << e.what();
  }
}

TEST(DdsWrapper, WaitSetWakesOnDataAndOnTheGuardAndTimesOut) {
  Participant p(next_domain());
  Topic<armap_msg_Command> topic(p, kCommandTopic);
  Reader<armap_msg_Command> reader(topic, command_qos());
  Writer<armap_msg_Command> writer(topic, command_qos());
  GuardCondition guard(p);
  WaitSet waitset(p);
  waitset.attach(reader);
  waitset.attach(guard);

  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(waitset.wait(100ms), 0U);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 90ms);

  std::thread other([&guard] {
    std::this_thread::sleep_for(50ms);
    guard.trigger();
  });
  EXPECT_EQ(waitset.wait(5s), 1U);
  other.join();
  EXPECT_TRUE(guard.triggered());
  guard.reset();
  EXPECT_FALSE(guard.triggered());

  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  writer.write(*Sample<armap_msg_Command>());
  EXPECT_EQ(waitset.wait(5s), 1U);
  // Level-triggered: still set while the sample is there, clear once it is taken.
  EXPECT_EQ(waitset.wait(0ms), 1U);
  std::vector<Sample<armap_msg_Command>> got;
  EXPECT_EQ(reader.take(got), 1U);
  EXPECT_EQ(waitset.wait(0ms), 0U);
}

TEST(DdsWrapper, MatchingIsSeenFromBothSidesAndWaitingForItTimesOut) {
  Participant p(next_domain());
  Topic<armap_msg_CommandResult> topic(p, kCommandResultTopic);
  Writer<armap_msg_CommandResult> writer(topic, command_qos());
  EXPECT_FALSE(writer.wait_for_readers(1, 100ms));
  EXPECT_EQ(writer.matched_readers(), 0U);
  Reader<armap_msg_CommandResult> reader(topic, command_qos());
  EXPECT_TRUE(writer.wait_for_readers(1, 5s));
  EXPECT_TRUE(reader.wait_for_writers(1, 5s));
  EXPECT_EQ(reader.matched_writers(), 1U);
  // Requested reliability above what is offered does not match: a reliable reader never sees a
  // best-effort writer (why the pad and the daemon take their QoS from one qos.hpp).
  Writer<armap_msg_CommandResult> best_effort_writer(topic, stream_qos(1));
  EXPECT_FALSE(reader.wait_for_writers(2, 300ms));
  EXPECT_EQ(reader.matched_writers(), 1U);
}

}  // namespace
}  // namespace armap::daemon::dds
