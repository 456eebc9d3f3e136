// The replayer as the daemon's systemd: the notify socket, the child process and its exit, the
// private network namespace. Real processes (/bin/sh scripts), real sockets.
#include <gtest/gtest.h>
#include <ifaddrs.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sys/stat.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <thread>

#include "armap/replay/daemon_process.hpp"
#include "armap/replay/local_addresses.hpp"
#include "armap/replay/network_namespace.hpp"
#include "armap/replay/notify_socket.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::replay {
namespace {

using std::chrono::milliseconds;

TEST(NotifyMessage, IsNewlineSeparatedAssignments) {
  EXPECT_EQ(parse_notify_message("READY=1\nSTATUS=sensors up\n"), (std::vector<std::string>{"READY=1", "STATUS=sensors up"}));
  EXPECT_EQ(parse_notify_message("STOPPING=1"), (std::vector<std::string>{"STOPPING=1"}));
  EXPECT_TRUE(parse_notify_message("\n\n").empty());
}

void send_to(const std::string& address, const std::string& text) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path, address.data(), address.size());
  if (address[0] == '@') a.sun_path[0] = '\0';
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address.size() + (address[0] == '@' ? 0 : 1));
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_EQ(::sendto(fd, text.data(), text.size(), 0, reinterpret_cast<sockaddr*>(&a), len),
            static_cast<ssize_t>(text.size()))
      << std::strerror(errno);
  ::close(fd);
}

TEST(NotifySocket, ReceivesWhatADaemonSendsOnAPathOrAnAbstractName) {
  const test::ScratchDir dir("armap_notify");
  for (const std::string& address : {dir.path("notify"), "@armap-notify-test-" + std::to_string(::getpid())}) {
    NotifySocket n(address);
    EXPECT_TRUE(n.receive().empty()) << "never blocks";
    send_to(address, "STATUS=configuring\n");
    send_to(address, "READY=1\nSTATUS=up");
    const std::vector<std::string> got = n.receive();
    EXPECT_EQ(got, (std::vector<std::string>{"STATUS=configuring", "READY=1", "STATUS=up"})) << address;
    EXPECT_TRUE(n.seen("READY=1"));
    EXPECT_FALSE(n.seen("STOPPING=1"));
    EXPECT_EQ(n.last_status(), "up");
  }
}

TEST(DaemonProcess, GetsNotifySocketAndItsExitStatusIsReported) {
  const test::ScratchDir dir("armap_daemon");
  NotifySocket n(dir.path("notify"));
  // The child sends its NOTIFY_SOCKET back through the socket it names, then exits 3.
  const std::string script = dir.path("d.sh");
  test::write_text(script, "#!/bin/sh\nprintf 'READY=1\\nSTATUS=%s' \"$NOTIFY_SOCKET\" | "
                           "python3 -c 'import socket,sys,os; s=socket.socket(socket.AF_UNIX,socket.SOCK_DGRAM); "
                           "s.sendto(sys.stdin.buffer.read(), os.environ[\"NOTIFY_SOCKET\"])'\necho on-stdout\nexit 3\n");
  ::chmod(script.c_str(), 0755);
  DaemonProcess d({script, {}, n.address()});
  const auto status = d.wait_exit(milliseconds(10000));
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(describe_wait_status(*status), "exited with status 3");
  EXPECT_FALSE(exited_cleanly(*status));
  n.receive();
  EXPECT_TRUE(n.seen("READY=1"));
  EXPECT_EQ(n.last_status(), dir.path("notify"));
}

TEST(DaemonProcess, SigtermEndsItAndAProgramThatCannotRunIsAnError) {
  DaemonProcess d({"/bin/sleep", {"30"}, "@unused"});
  EXPECT_FALSE(d.poll_exit().has_value());
  d.signal(SIGTERM);
  const auto status = d.wait_exit(milliseconds(5000));
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(describe_wait_status(*status), "was killed by signal 15 (Terminated)");
  try {
    DaemonProcess missing({"/no/such/armapd", {}, "@unused"});
    FAIL() << "started a program that does not exist";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), ENOENT);
    EXPECT_NE(std::string(e.what()).find("/no/such/armapd"), std::string::npos) << e.what();
  }
}

TEST(DaemonProcess, ADaemonStillRunningWhenTheReplayEndsIsKilledNotLeftBehind) {
  pid_t pid = -1;
  {
    DaemonProcess d({"/bin/sleep", {"30"}, "@unused"});
    pid = d.pid();
    EXPECT_EQ(::kill(pid, 0), 0);
  }
  EXPECT_EQ(::kill(pid, 0), -1) << "reaped";
  EXPECT_EQ(errno, ESRCH);
}

TEST(FindDaemonProgram, TakesTheFirstExecutableOnPath) {
  const test::ScratchDir dir("armap_find_daemon");
  test::write_text(dir.path("a/armap-test-daemon"), "#!/bin/sh\n");  // not executable: skipped
  test::write_text(dir.path("b/armap-test-daemon"), "#!/bin/sh\n");
  ::chmod(dir.path("b/armap-test-daemon").c_str(), 0755);
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path != nullptr ? old_path : "";
  ::setenv("PATH", (dir.path("a") + ":" + dir.path("b")).c_str(), 1);
  EXPECT_EQ(find_daemon_program("armap-test-daemon"), dir.path("b/armap-test-daemon"));
  EXPECT_EQ(find_daemon_program("armap-no-such-daemon"), "");
  ::setenv("PATH", saved.c_str(), 1);
}

// In a child process, so this test binary stays in its namespace.
TEST(NetworkNamespace, APrivateNamespaceGetsLoUpAndTheRigsAddresses) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const int e = enter_private_network_namespace();
    if (e == EPERM) ::_exit(77);
    if (e != 0) ::_exit(10);
    add_interface_address("lo", {192, 168, 1, 200});
    add_interface_address("lo", {192, 168, 1, 200});  // already there: fine
    const std::vector<InterfaceAddress> ifs = current_interface_addresses();
    const bool lo_up = is_local({127, 0, 0, 1}, ifs);
    const bool added = is_local({192, 168, 1, 200}, ifs);
    const bool alone = ifs.size() == 2;  // lo's 127.0.0.1 and ours: nothing of the machine's network
    ::_exit(lo_up && added && alone ? 0 : 11);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 77) GTEST_SKIP() << "unshare(CLONE_NEWNET) is not permitted here (needs CAP_SYS_ADMIN)";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace armap::replay
