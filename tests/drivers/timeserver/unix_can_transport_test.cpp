// The UNIX-socket CAN transport for real: two sockets and two processes, loss-free ordering under
// back-pressure, kernel receive stamps, datagrams of the wrong size rejected, addresses.
#include "armap/timeserver/unix_can_transport.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "armap/timeserver/ts_codec.hpp"
#include "ts_test_util.hpp"

namespace armap::timeserver {
namespace {

using test::TempDir;

HostNs realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<HostNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

bool readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) == 1 && (p.revents & POLLIN) != 0;
}

struct can_frame numbered(std::uint32_t n) {
  return encode_ts_frame(ImuPulseEvent{n, (n % 100) * 10000}, TsIds{});
}

struct Pair {
  explicit Pair(const TempDir& dir)
      : a({dir.path("a.sock"), dir.path("b.sock"), "can0", 0}),
        b({dir.path("b.sock"), dir.path("a.sock"), "can0", 0}) {}
  UnixCanTransport a;
  UnixCanTransport b;
};

// Sends `n` numbered frames from `from`, draining `to` whenever the peer's queue is full (AF_UNIX
// datagram sockets refuse more than net.unix.max_dgram_qlen waiting datagrams, 10 by default):
// back-pressure shows as kWouldBlock and loses nothing.
std::vector<ReceivedCanFrame> pump(CanTransport& from, CanTransport& to, std::uint32_t n) {
  std::vector<ReceivedCanFrame> got;
  std::vector<ReceivedCanFrame> batch(64);
  for (std::uint32_t i = 0; i < n;) {
    const CanSendStatus s = from.send(numbered(i));
    if (s == CanSendStatus::kSent) {
      ++i;
      continue;
    }
    EXPECT_EQ(s, CanSendStatus::kWouldBlock) << std::strerror(from.stats().last_errno);
    if (s != CanSendStatus::kWouldBlock) return got;
    readable(to.poll_fd(), 1000);
    const std::size_t k = to.receive(batch);
    got.insert(got.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(k));
  }
  while (readable(to.poll_fd(), 0)) {
    const std::size_t k = to.receive(batch);
    got.insert(got.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(k));
  }
  return got;
}

void expect_numbered(const std::vector<ReceivedCanFrame>& got, std::uint32_t n) {
  ASSERT_EQ(got.size(), n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const TsDecodeResult r = decode_ts_frame(got[i].frame, TsIds{});
    ASSERT_TRUE(r.ok()) << i;
    ASSERT_EQ(std::get<ImuPulseEvent>(r.message).sequence, i) << "out of order or lost";
  }
}

TEST(UnixCanTransport, LossFreeInOrderUnderBackPressure) {
  TempDir dir;
  Pair p(dir);
  const std::vector<ReceivedCanFrame> got = pump(p.a, p.b, 5000);
  expect_numbered(got, 5000);
  EXPECT_EQ(p.a.stats().frames_sent, 5000u);
  EXPECT_EQ(p.b.stats().frames_received, 5000u);
  EXPECT_GT(p.a.stats().sends_would_block, 0u) << "the peer queue never filled: back-pressure untested";
  EXPECT_EQ(p.b.stats().rejected_records, 0u);
  EXPECT_EQ(p.b.stats().kernel_drops, 0u);
  // And the other way round on the same pair.
  expect_numbered(pump(p.b, p.a, 300), 300);
}

TEST(UnixCanTransport, KernelStampsTheReceive) {
  TempDir dir;
  Pair p(dir);
  const HostNs before = realtime_ns();
  ASSERT_EQ(p.a.send(numbered(1)), CanSendStatus::kSent);
  ASSERT_EQ(p.a.send(numbered(2)), CanSendStatus::kSent);
  ASSERT_TRUE(readable(p.b.poll_fd(), 1000));
  ::usleep(20000);  // the stamp is the kernel's queueing time, not the time of the receive call
  ReceivedCanFrame out[4];
  const HostNs call = realtime_ns();
  ASSERT_EQ(p.b.receive(out), 2u);
  EXPECT_EQ(p.b.stats().missing_timestamps, 0u) << "SO_TIMESTAMPNS gave no stamp on AF_UNIX";
  EXPECT_GE(out[0].host_ns, before);
  EXPECT_LE(out[0].host_ns, out[1].host_ns);
  EXPECT_LT(out[1].host_ns, call - 10'000'000) << "stamp taken at the receive call, not on arrival";
}

TEST(UnixCanTransport, TwoProcesses) {
  TempDir dir;
  UnixCanTransport host({dir.path("daemon.sock"), dir.path("ts.sock"), "can0", 0});
  const std::uint32_t n = 2000;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The time-server side, in its own process: send everything, retrying while the queue is full.
    int rc = 0;
    try {
      UnixCanTransport ts({dir.path("ts.sock"), dir.path("daemon.sock"), "can0", 0});
      for (std::uint32_t i = 0; i < n;) {
        const CanSendStatus s = ts.send(numbered(i));
        if (s == CanSendStatus::kSent) {
          ++i;
        } else if (s == CanSendStatus::kWouldBlock) {
          ::usleep(200);
        } else {
          rc = 2;
          break;
        }
      }
    } catch (...) {
      rc = 3;
    }
    ::_exit(rc);
  }
  std::vector<ReceivedCanFrame> got, batch(32);
  while (got.size() < n && readable(host.poll_fd(), 5000)) {
    const std::size_t k = host.receive(batch);
    got.insert(got.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(k));
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  expect_numbered(got, n);
  for (std::size_t i = 1; i < got.size(); ++i) ASSERT_LE(got[i - 1].host_ns, got[i].host_ns) << i;
}

// Datagrams that are not exactly one struct can_frame are dropped and counted; the records around
// them arrive untouched.
TEST(UnixCanTransport, RejectsDatagramsOfTheWrongSize) {
  TempDir dir;
  UnixCanTransport rx({dir.path("rx.sock"), "", "can0", 0});
  const int raw = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(raw, 0);
  sockaddr_un to{};
  to.sun_family = AF_UNIX;
  std::strcpy(to.sun_path, dir.path("rx.sock").c_str());
  auto send_bytes = [&](const void* data, std::size_t len) {
    ASSERT_EQ(::sendto(raw, data, len, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to),
              static_cast<ssize_t>(len));
  };
  std::uint8_t junk[80];
  std::memset(junk, 0xA5, sizeof junk);
  const struct can_frame f0 = numbered(0), f1 = numbered(1), f2 = numbered(2);
  send_bytes(&f0, sizeof f0);
  send_bytes(junk, 0);
  send_bytes(junk, 1);
  send_bytes(junk, sizeof(struct can_frame) - 1);
  send_bytes(&f1, sizeof f1);
  send_bytes(junk, sizeof(struct can_frame) + 1);
  send_bytes(junk, 72);  // a CAN FD frame (struct canfd_frame)
  send_bytes(&f2, sizeof f2);
  ::close(raw);
  ReceivedCanFrame out[16];
  ASSERT_EQ(rx.receive(out), 3u);
  EXPECT_EQ(rx.stats().rejected_records, 5u);
  for (std::uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(std::memcmp(&out[i].frame, &(i == 0 ? f0 : i == 1 ? f1 : f2), sizeof f0), 0) << i;
  }
}

TEST(UnixCanTransport, ReceiveFillsAtMostTheSpan) {
  TempDir dir;
  Pair p(dir);
  for (std::uint32_t i = 0; i < 7; ++i) ASSERT_EQ(p.a.send(numbered(i)), CanSendStatus::kSent);
  ReceivedCanFrame out[3];
  std::vector<ReceivedCanFrame> got;
  for (int round = 0; round < 4; ++round) {
    const std::size_t k = p.b.receive(out);
    EXPECT_LE(k, 3u);
    got.insert(got.end(), out, out + k);
  }
  expect_numbered(got, 7);
  EXPECT_FALSE(readable(p.b.poll_fd(), 0));
  EXPECT_EQ(p.b.receive(out), 0u);
}

TEST(UnixCanTransport, AbsentPeerIsWouldBlockNotAnError) {
  TempDir dir;
  UnixCanTransport a({dir.path("a.sock"), dir.path("nobody.sock"), "can0", 0});
  EXPECT_EQ(a.send(numbered(0)), CanSendStatus::kWouldBlock);
  EXPECT_EQ(a.stats().sends_would_block, 1u);
  EXPECT_TRUE(a.stats().last_errno == ENOENT || a.stats().last_errno == ECONNREFUSED) << a.stats().last_errno;
  // The peer comes up later: the same transport now reaches it.
  UnixCanTransport b({dir.path("nobody.sock"), "", "can0", 0});
  EXPECT_EQ(a.send(numbered(1)), CanSendStatus::kSent);
  ReceivedCanFrame out[2];
  EXPECT_EQ(b.receive(out), 1u);
}

TEST(UnixCanTransport, AbstractAddresses) {
  const std::string base = "@armap-ts-test-" + std::to_string(::getpid());
  UnixCanTransport a({base + "-a", base + "-b", "can0", 0});
  UnixCanTransport b({base + "-b", base + "-a", "vcan7", 0});
  ASSERT_EQ(a.send(numbered(42)), CanSendStatus::kSent);
  ReceivedCanFrame out[2];
  ASSERT_TRUE(readable(b.poll_fd(), 1000));
  ASSERT_EQ(b.receive(out), 1u);
  EXPECT_EQ(std::memcmp(&out[0].frame, &(static_cast<const struct can_frame&>(numbered(42))), 16), 0);
  EXPECT_EQ(b.interface_name(), "vcan7");
}

TEST(UnixCanTransport, AddressProblemsThrowWithTheAddress) {
  TempDir dir;
  // A stale socket file (its process died) is replaced...
  {
    const int s = ::socket(AF_UNIX, SOCK_DGRAM, 0);
    sockaddr_un sun{};
    sun.sun_family = AF_UNIX;
    std::strcpy(sun.sun_path, dir.path("stale.sock").c_str());
    ASSERT_EQ(::bind(s, reinterpret_cast<const sockaddr*>(&sun), sizeof sun), 0);
    ::close(s);
  }
  ASSERT_TRUE(std::filesystem::exists(dir.path("stale.sock")));
  { UnixCanTransport t({dir.path("stale.sock"), "", "can0", 0}); }
  EXPECT_FALSE(std::filesystem::exists(dir.path("stale.sock"))) << "the destructor leaves its socket file";
  // ...but a regular file is never removed.
  std::ofstream(dir.path("file")) << "keep me";
  try {
    UnixCanTransport t({dir.path("file"), "", "can0", 0});
    ADD_FAILURE() << "bound over a regular file";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), EADDRINUSE);
    EXPECT_NE(std::string(e.what()).find(dir.path("file")), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::exists(dir.path("file")));
  EXPECT_THROW(UnixCanTransport({std::string(200, 'x'), "", "can0", 0}), std::system_error);
  EXPECT_THROW(UnixCanTransport({"", "", "can0", 0}), std::system_error);
}

}  // namespace
}  // namespace armap::timeserver
