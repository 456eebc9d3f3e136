// SocketCAN on a virtual bus (vcan0): two raw sockets, the rig-id receive filter, kernel stamps.
// Skipped, saying what is missing, where the kernel has no CAN sockets or no vcan interface.
#include "armap/timeserver/socketcan_transport.hpp"

#include <gtest/gtest.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <system_error>
#include <vector>

#include "armap/timeserver/ts_codec.hpp"
#include "ts_test_util.hpp"

namespace armap::timeserver {
namespace {

constexpr const char* kVcan = "vcan0";

bool readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) == 1;
}

class SocketCanOnVcan : public ::testing::Test {
 protected:
  void SetUp() override {
    const int probe = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (probe < 0) {
      GTEST_SKIP() << "this kernel has no SocketCAN: socket(PF_CAN, SOCK_RAW, CAN_RAW) failed with "
                   << std::strerror(errno) << " (needs CONFIG_CAN and CONFIG_CAN_RAW, plus the vcan module)";
    }
    ::close(probe);
    if (if_nametoindex(kVcan) == 0) {
      // As root, make the bus the way the brief of this test says; quietly, the skip says why.
      (void)std::system("(modprobe vcan; ip link add dev vcan0 type vcan; ip link set up vcan0) >/dev/null 2>&1");
    }
    if (if_nametoindex(kVcan) == 0) {
      GTEST_SKIP() << "no interface " << kVcan
                   << ": `modprobe vcan; ip link add dev vcan0 type vcan; ip link set up vcan0` failed (vcan module "
                      "missing or not root)";
    }
  }
  SocketCanOptions options() const {
    SocketCanOptions o;
    o.interface = kVcan;
    return o;
  }
};

TEST_F(SocketCanOnVcan, FramesCrossTheBusStamped) {
  SocketCanTransport daemon(options()), board(options());
  timespec t0{};
  clock_gettime(CLOCK_REALTIME, &t0);
  const HostNs before = static_cast<HostNs>(t0.tv_sec) * kNsPerSecond + t0.tv_nsec;
  const TsIds ids;
  const std::vector<TsMessage> sent = {PpsEvent{1'778'578'200'000'000}, ImuPulseEvent{7, 0},
                                       CamFiredEvent{3, 0x0F, 1234}, StatusEvent{0x0D, 12, 600}};
  for (const TsMessage& m : sent) ASSERT_EQ(board.send(encode_ts_frame(m, ids)), CanSendStatus::kSent);
  std::vector<ReceivedCanFrame> got, batch(8);
  while (got.size() < sent.size() && readable(daemon.poll_fd(), 1000)) {
    const std::size_t k = daemon.receive(batch);
    got.insert(got.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(k));
  }
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const TsDecodeResult r = decode_ts_frame(got[i].frame, ids);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.message, sent[i]);
    EXPECT_GE(got[i].host_ns, before);
  }
  EXPECT_EQ(daemon.stats().missing_timestamps, 0u);
  // The sender does not hear itself (CAN_RAW_RECV_OWN_MSGS off).
  ReceivedCanFrame own[4];
  EXPECT_EQ(board.receive(own), 0u);
}

TEST_F(SocketCanOnVcan, FilterPassesOnlyTheRigIds) {
  SocketCanTransport daemon(options());
  SocketCanOptions all = options();
  all.filter_rig_ids = false;
  SocketCanTransport board(all);
  const TsIds ids;
  ASSERT_EQ(board.send(test::raw_frame(0x123, {1, 2, 3})), CanSendStatus::kSent);  // other id
  ASSERT_EQ(board.send(test::raw_frame(0x080 | CAN_EFF_FLAG, {0, 0, 0, 0, 0, 0, 0, 0})), CanSendStatus::kSent);
  ASSERT_EQ(board.send(test::raw_frame(0x081 | CAN_RTR_FLAG, {}, 8)), CanSendStatus::kSent);  // counted
  ASSERT_EQ(board.send(encode_ts_frame(PpsEvent{5}, ids)), CanSendStatus::kSent);
  std::vector<ReceivedCanFrame> got, batch(8);
  while (readable(daemon.poll_fd(), 200)) {
    const std::size_t k = daemon.receive(batch);
    got.insert(got.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(k));
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(decode_ts_frame(got[0].frame, ids).error, TsFrameError::kRemoteFrame);
  EXPECT_TRUE(decode_ts_frame(got[1].frame, ids).ok());
}

TEST_F(SocketCanOnVcan, UnknownInterfaceNamesItself) {
  SocketCanOptions o;
  o.interface = "nocan9";
  try {
    SocketCanTransport t(o);
    ADD_FAILURE() << "opened a missing interface";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("nocan9"), std::string::npos) << e.what();
  }
}

// Runs everywhere: where the kernel has no CAN, opening fails with the step and the errno.
TEST(SocketCanTransport, FailureSaysWhichStep) {
  SocketCanOptions o;
  o.interface = "can0";
  try {
    SocketCanTransport t(o);
    GTEST_SKIP() << "can0 exists on this machine; nothing to refuse";
  } catch (const std::system_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("can0"), std::string::npos) << what;
    if (e.code().value() == EAFNOSUPPORT) {
      EXPECT_NE(what.find("socket(PF_CAN"), std::string::npos) << what;
    }
  }
  o.interface = std::string(IFNAMSIZ, 'x');
  EXPECT_THROW(SocketCanTransport{o}, std::system_error);
}

}  // namespace
}  // namespace armap::timeserver
