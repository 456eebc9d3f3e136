// Notifier against a fake service manager: a datagram socket bound where NOTIFY_SOCKET says
// (a path, and an abstract '@' name as systemd uses), receiving what the daemon would send; the
// watchdog interval from WATCHDOG_USEC / WATCHDOG_PID; no-op without NOTIFY_SOCKET.
#include "armap/daemon/sd_notify.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

#include "armap/test/scratch_dir.hpp"

namespace armap::daemon {
namespace {

using namespace std::chrono_literals;

// A bound AF_UNIX datagram socket: `name` is a path, or "@name" for the abstract namespace.
class FakeManagerSocket {
 public:
  explicit FakeManagerSocket(const std::string& name) : fd_(::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::memcpy(address.sun_path, name.data(), name.size());
    if (name[0] == '@') address.sun_path[0] = '\0';
    const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size());
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&address), length) == 0;
    const timeval timeout{1, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  }
  ~FakeManagerSocket() { ::close(fd_); }
  FakeManagerSocket(const FakeManagerSocket&) = delete;
  FakeManagerSocket& operator=(const FakeManagerSocket&) = delete;

  bool bound() const { return bound_; }

  // The next datagram, or nullopt after a second without one.
  std::optional<std::string> receive() {
    char buffer[4096];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n < 0) return std::nullopt;
    return std::string(buffer, static_cast<std::size_t>(n));
  }

 private:
  int fd_;
  bool bound_ = false;
};

class NotifierTest : public ::testing::Test {
 protected:
  void SetUp() override { clear(); }
  void TearDown() override { clear(); }
  static void clear() {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    ::unsetenv("WATCHDOG_PID");
  }

  // READY, WATCHDOG, STATUS, STOPPING through a manager bound at `name`.
  static void expect_the_protocol_through(const std::string& name) {
    FakeManagerSocket manager(name);
    ASSERT_TRUE(manager.bound()) << name << ": " << std::strerror(errno);
    ::setenv("NOTIFY_SOCKET", name.c_str(), 1);
    ::setenv("WATCHDOG_USEC", "3000000", 1);
    const Notifier notifier;
    EXPECT_TRUE(notifier.enabled());
    EXPECT_EQ(notifier.watchdog_interval(), std::optional<std::chrono::microseconds>(1500ms));
    EXPECT_FALSE(notifier.ready());
    EXPECT_FALSE(notifier.watchdog());
    EXPECT_FALSE(notifier.status("recording\nbundle 3"));
    EXPECT_FALSE(notifier.stopping());
    EXPECT_EQ(manager.receive(), "READY=1");
    EXPECT_EQ(manager.receive(), "WATCHDOG=1");
    EXPECT_EQ(manager.receive(), "STATUS=recording bundle 3");  // one assignment, not two
    EXPECT_EQ(manager.receive(), "STOPPING=1");
  }
};

TEST_F(NotifierTest, SpeaksTheProtocolToASocketPath) {
  const test::ScratchDir scratch("armap-notify-test");
  expect_the_protocol_through(scratch.path("notify"));
}

TEST_F(NotifierTest, SpeaksTheProtocolToAnAbstractSocket) {
  expect_the_protocol_through("@armap-notify-test-" + std::to_string(::getpid()));
}

TEST_F(NotifierTest, IsANoOpWithoutNotifySocket) {
  const std::string name = "@armap-notify-test-quiet-" + std::to_string(::getpid());
  FakeManagerSocket manager(name);
  ASSERT_TRUE(manager.bound());
  ::setenv("WATCHDOG_USEC", "3000000", 1);  // a watchdog without a manager is no watchdog
  const Notifier notifier;
  EXPECT_FALSE(notifier.enabled());
  EXPECT_EQ(notifier.watchdog_interval(), std::nullopt);
  EXPECT_FALSE(notifier.ready());
  EXPECT_FALSE(notifier.watchdog());
  EXPECT_EQ(manager.receive(), std::nullopt);
}

TEST_F(NotifierTest, AsksForNoWatchdogWithoutWatchdogUsec) {
  const std::string name = "@armap-notify-test-nowd-" + std::to_string(::getpid());
  FakeManagerSocket manager(name);
  ::setenv("NOTIFY_SOCKET", name.c_str(), 1);
  EXPECT_EQ(Notifier().watchdog_interval(), std::nullopt);
}

TEST_F(NotifierTest, TheWatchdogIsForTheProcessWatchdogPidNames) {
  const std::string name = "@armap-notify-test-pid-" + std::to_string(::getpid());
  FakeManagerSocket manager(name);
  ::setenv("NOTIFY_SOCKET", name.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "5000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  EXPECT_EQ(Notifier().watchdog_interval(), std::optional<std::chrono::microseconds>(2500ms));
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);  // meant for another process
  EXPECT_EQ(Notifier().watchdog_interval(), std::nullopt);
}

TEST_F(NotifierTest, ReportsAManagerThatIsGone) {
  const test::ScratchDir scratch("armap-notify-test");
  ::setenv("NOTIFY_SOCKET", scratch.path("nobody-listens").c_str(), 1);
  const Notifier notifier;
  EXPECT_TRUE(notifier.enabled());
  const std::error_code error = notifier.ready();
  EXPECT_TRUE(error);
  EXPECT_EQ(error.value(), ENOENT) << error.message();
}

}  // namespace
}  // namespace armap::daemon
