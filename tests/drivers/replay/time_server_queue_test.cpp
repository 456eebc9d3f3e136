// The time server's queue against a receiver that stops reading: a UNIX datagram socket takes 10
// frames, then the head waits and is retried (counted), the pulse behind it waits too, nothing is
// dropped, everything goes out in order once the receiver reads again; a receiver that never
// reads again fails the queue after the give-up time, saying why.
#include "time_server_queue.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "armap/test/scratch_dir.hpp"
#include "armap/timeserver/unix_can_transport.hpp"

namespace armap::replay::detail {
namespace {

using std::chrono::milliseconds;

struct Bus {
  explicit Bus(const std::string& tag)
      : rx({"@armap-tsq-rx-" + tag + std::to_string(::getpid()), "", "can0", 0}),
        tx({"@armap-tsq-tx-" + tag + std::to_string(::getpid()), "@armap-tsq-rx-" + tag + std::to_string(::getpid()),
            "can0", 0}) {}
  std::vector<std::uint8_t> drain() {
    std::vector<std::uint8_t> seqs;
    std::array<timeserver::ReceivedCanFrame, 64> frames{};
    std::size_t n = 0;
    while ((n = rx.receive(frames)) > 0) {
      for (std::size_t i = 0; i < n; ++i) seqs.push_back(frames[i].frame.data[0]);
    }
    return seqs;
  }
  timeserver::UnixCanTransport rx, tx;
};

TimeServerAction frame(std::uint8_t k) {
  TimeServerAction a;
  a.frame.can_id = 0x081;
  a.frame.len = 8;
  a.frame.data[0] = k;
  return a;
}

TEST(TimeServerQueue, AFullReceiverHoldsTheQueueAndNothingIsDropped) {
  const armap::test::ScratchDir dir("armap_tsq");
  xsens::emulator::Mti3EmulatorOptions eo;
  eo.link_path = dir.path("imu");
  xsens::emulator::Mti3Emulator emulator(eo);
  Bus bus("full");
  std::vector<std::string> sent;  // in the order the queue handed them over
  TimeServerQueue q(bus.tx, emulator, milliseconds(5000), "UNIX socket @test",
                    [&sent](const TimeServerAction& a, ReplayClock::time_point) {
                      sent.push_back(a.kind == TimeServerAction::Kind::kPulse ? "pulse" : std::to_string(a.frame.data[0]));
                    });
  for (std::uint8_t k = 0; k < 30; ++k) {
    q.push(frame(k));
    if (k == 14) {
      TimeServerAction pulse;
      pulse.kind = TimeServerAction::Kind::kPulse;
      q.push(pulse);  // goes out right after frame 14, never before it
    }
  }
  EXPECT_EQ(q.flush(), TimeServerQueue::Flush::kBlocked);
  const std::size_t first = sent.size();
  EXPECT_GE(first, 10u) << "the receiver's queue (net.unix.max_dgram_qlen) takes 10";
  EXPECT_LT(first, 31u);
  EXPECT_EQ(q.flush(), TimeServerQueue::Flush::kBlocked);
  EXPECT_GE(q.retries(), 2u);
  std::vector<std::uint8_t> got;
  while (q.flush() != TimeServerQueue::Flush::kEmpty) {
    const std::vector<std::uint8_t> more = bus.drain();
    got.insert(got.end(), more.begin(), more.end());
  }
  const std::vector<std::uint8_t> rest = bus.drain();
  got.insert(got.end(), rest.begin(), rest.end());
  ASSERT_EQ(got.size(), 30u);
  for (std::uint8_t k = 0; k < 30; ++k) EXPECT_EQ(got[k], k);
  ASSERT_EQ(sent.size(), 31u);
  EXPECT_EQ(sent[14], "14");
  EXPECT_EQ(sent[15], "pulse");
  EXPECT_EQ(sent[16], "15");
}

TEST(TimeServerQueue, AReceiverThatNeverReadsAgainFailsTheQueueAfterTheGiveUp) {
  const armap::test::ScratchDir dir("armap_tsq");
  xsens::emulator::Mti3EmulatorOptions eo;
  eo.link_path = dir.path("imu");
  xsens::emulator::Mti3Emulator emulator(eo);
  Bus bus("stuck");
  TimeServerQueue q(bus.tx, emulator, milliseconds(50), "UNIX socket @armap-can",
                    [](const TimeServerAction&, ReplayClock::time_point) {});
  for (std::uint8_t k = 0; k < 20; ++k) q.push(frame(k));
  const auto start = ReplayClock::now();
  TimeServerQueue::Flush f = q.flush();
  while (f == TimeServerQueue::Flush::kBlocked) {
    std::this_thread::sleep_for(milliseconds(5));
    f = q.flush();
  }
  EXPECT_EQ(f, TimeServerQueue::Flush::kFailed);
  EXPECT_GE(ReplayClock::now() - start, milliseconds(50));
  EXPECT_EQ(q.error(),
            "the daemon's UNIX socket @armap-can took no CAN frame for 50 ms (its queue stayed full, or nothing is bound "
            "there): is the daemon running with this rig?");
  EXPECT_FALSE(q.empty()) << "what was not sent is still there, not dropped";
}

}  // namespace
}  // namespace armap::replay::detail
