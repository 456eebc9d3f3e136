// apply_thread_settings and lock_memory against the real kernel: success where this process has
// the right (as root here: CAP_SYS_NICE, CAP_IPC_LOCK), and the refusal paths in a forked child
// that lowers its resource limits and gives up its capabilities by becoming nobody, checking the
// one-line message the daemon will log.
#include "armap/daemon/thread_setup.hpp"

#include <gtest/gtest.h>
#include <grp.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace armap::daemon {
namespace {

constexpr int kCapIpcLock = 14;  // linux/capability.h
constexpr int kCapSysNice = 23;

// The sanitizer runtimes replace mlockall with a no-op that succeeds (their shadow memory is too
// big to lock), so lock_memory cannot be refused in such a build.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
constexpr bool kMlockallIsReal = false;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer)
constexpr bool kMlockallIsReal = false;
#else
constexpr bool kMlockallIsReal = true;
#endif
#else
constexpr bool kMlockallIsReal = true;
#endif
#define SKIP_WITHOUT_REAL_MLOCKALL() \
  if (!kMlockallIsReal) GTEST_SKIP() << "this sanitizer build replaces mlockall with a no-op"

// From /proc, not through the library under test.
bool has_capability(int capability) {
  std::ifstream status("/proc/thread-self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("CapEff:", 0) == 0) return ((std::stoull(line.substr(7), nullptr, 16) >> capability) & 1U) != 0;
  }
  return false;
}

struct ChildResult {
  int exit_code = -1;
  std::string output;
};

// Runs `body` in a forked child and returns what it wrote. The child never returns into GTest.
ChildResult run_in_child(const std::function<std::string()>& body) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    const std::string text = body();
    const ssize_t written = ::write(fds[1], text.data(), text.size());
    ::_exit(written == static_cast<ssize_t>(text.size()) ? 0 : 3);
  }
  ::close(fds[1]);
  ChildResult result;
  char buffer[512];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;) result.output.append(buffer, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  if (::waitpid(pid, &status, 0) == pid && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  return result;
}

// In the child: both limits of `resource` down to `value` (always allowed), then, as root, become
// nobody, which clears every capability. Returns a reason when the child still holds `capability`.
std::string lower_limit_and_drop_rights(int resource, rlim_t value, int capability) {
  const rlimit limit{value, value};
  if (::setrlimit(resource, &limit) != 0) return "SKIP setrlimit failed";
  if (::geteuid() == 0 && (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0)) {
    return "SKIP could not become nobody";
  }
  return has_capability(capability) ? "SKIP the child still holds the capability" : "";
}

std::vector<int> cpus_now() {
  cpu_set_t set;
  CPU_ZERO(&set);
  ::pthread_getaffinity_np(::pthread_self(), sizeof set, &set);
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
  }
  return cpus;
}

// Runs `body` on a fresh thread, so the settings never stick to the test's own thread.
void on_new_thread(const std::function<void()>& body) { std::thread(body).join(); }

TEST(ThreadSetup, NamesTheThreadAndKeepsSchedOther) {
  on_new_thread([] {
    const ThreadSetupReport report = apply_thread_settings("decode", {});
    EXPECT_TRUE(report.ok());
    EXPECT_EQ(report.name.status, StepStatus::kOk);
    EXPECT_EQ(report.affinity.status, StepStatus::kSkipped);
    char name[16] = {};
    ::pthread_getname_np(::pthread_self(), name, sizeof name);
    EXPECT_STREQ(name, "decode");
    EXPECT_EQ(::sched_getscheduler(0), SCHED_OTHER);
    EXPECT_EQ(report.describe(), "thread decode: SCHED_OTHER, inherited cpus");
  });
}

TEST(ThreadSetup, TakesSchedFifoWhereTheProcessMay) {
  rlimit rtprio{};
  ::getrlimit(RLIMIT_RTPRIO, &rtprio);
  const bool may = has_capability(kCapSysNice) || rtprio.rlim_cur >= 10;
  on_new_thread([may] {
    const ThreadSetupReport report = apply_thread_settings("lidar_rx", {10, {}});
    if (!may) {
      EXPECT_TRUE(report.scheduling.failed());
      EXPECT_NE(report.describe().find("SCHED_FIFO priority 10 refused (EPERM: no CAP_SYS_NICE"), std::string::npos)
          << report.describe();
      return;
    }
    if (report.scheduling.failed()) {
      // Allowed and still refused: only realtime group scheduling does that, and the line says so.
      EXPECT_NE(report.scheduling.reason.find("CONFIG_RT_GROUP_SCHED"), std::string::npos) << report.describe();
      return;
    }
    int policy = -1;
    sched_param param{};
    ::pthread_getschedparam(::pthread_self(), &policy, &param);
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(param.sched_priority, 10);
    EXPECT_EQ(report.describe(), "thread lidar_rx: SCHED_FIFO priority 10, inherited cpus");
  });
}

TEST(ThreadSetup, WithoutCapabilityOrRlimitTheRefusalNamesBoth) {
  const ChildResult child = run_in_child([] {
    const std::string skip = lower_limit_and_drop_rights(RLIMIT_RTPRIO, 0, kCapSysNice);
    if (!skip.empty()) return skip;
    const ThreadSetupReport report = apply_thread_settings("lidar_rx", {60, {}});
    return report.describe() + "\n" + std::to_string(report.scheduling.error) + (report.name.failed() ? " name failed" : "");
  });
  ASSERT_EQ(child.exit_code, 0);
  if (child.output.rfind("SKIP", 0) == 0) GTEST_SKIP() << child.output;
  EXPECT_EQ(child.output,
            "thread lidar_rx: SCHED_FIFO priority 60 refused (EPERM: no CAP_SYS_NICE and RLIMIT_RTPRIO 0; the unit sets "
            "LimitRTPRIO=)\n" +
                std::to_string(EPERM));
}

// The unit's way: no capability, RLIMIT_RTPRIO 70 (LimitRTPRIO=70). Needs a hard limit of 70 or
// CAP_SYS_RESOURCE to set up, which not every machine gives the tests.
TEST(ThreadSetup, RlimitRtprioAloneGrantsFifoUpToItsValue) {
  const ChildResult child = run_in_child([] {
    const rlimit seventy{70, 70};
    if (::setrlimit(RLIMIT_RTPRIO, &seventy) != 0) {
      return std::string("SKIP cannot raise RLIMIT_RTPRIO to 70 here (hard limit below, no CAP_SYS_RESOURCE)");
    }
    const std::string skip = lower_limit_and_drop_rights(RLIMIT_RTPRIO, 70, kCapSysNice);
    if (!skip.empty()) return skip;
    const std::string granted = apply_thread_settings("lidar_rx", {60, {}}).describe();
    const std::string refused = apply_thread_settings("lidar_rx", {80, {}}).describe();
    return granted + "\n" + refused;
  });
  ASSERT_EQ(child.exit_code, 0);
  if (child.output.rfind("SKIP", 0) == 0) GTEST_SKIP() << child.output;
  EXPECT_EQ(child.output,
            "thread lidar_rx: SCHED_FIFO priority 60, inherited cpus\n"
            "thread lidar_rx: SCHED_FIFO priority 80 refused (EPERM: no CAP_SYS_NICE and RLIMIT_RTPRIO 70 < 80; the unit "
            "sets LimitRTPRIO=)");
}

TEST(ThreadSetup, APriorityOutOfRangeIsRefusedWithTheRange) {
  on_new_thread([] {
    const ThreadSetupReport report = apply_thread_settings("bad_prio", {120, {}});
    EXPECT_EQ(report.scheduling.error, EINVAL);
    EXPECT_EQ(report.describe(),
              "thread bad_prio: SCHED_FIFO priority 120 refused (EINVAL: priority 120 outside 0 (SCHED_OTHER) and 1..99 "
              "(SCHED_FIFO))");
  });
}

TEST(ThreadSetup, ANameLongerThanTheKernelsLimitIsRefused) {
  on_new_thread([] {
    const ThreadSetupReport report = apply_thread_settings("lidar_receive_thread", {});
    EXPECT_FALSE(report.ok());
    EXPECT_EQ(report.name.error, ERANGE);
    EXPECT_EQ(report.scheduling.status, StepStatus::kOk);  // the other steps still ran
    EXPECT_EQ(report.describe(),
              "thread lidar_receive_thread: name refused (ERANGE: a thread name is at most 15 bytes, "
              "'lidar_receive_thread' has 20)");
  });
}

TEST(ThreadSetup, PinsToAnAvailableCpu) {
  const int cpu = cpus_now().back();
  on_new_thread([cpu] {
    const ThreadSetupReport report = apply_thread_settings("pinned", {0, {cpu}});
    EXPECT_TRUE(report.ok()) << report.describe();
    EXPECT_EQ(cpus_now(), std::vector<int>{cpu});
    EXPECT_EQ(report.describe(), "thread pinned: SCHED_OTHER, cpus " + std::to_string(cpu));
  });
}

TEST(ThreadSetup, CpusTheMachineDoesNotHaveAreRefused) {
  const std::vector<int> allowed = cpus_now();
  ASSERT_LT(allowed.back(), CPU_SETSIZE - 1) << "this machine has CPU " << CPU_SETSIZE - 1;
  const int absent = CPU_SETSIZE - 1;
  on_new_thread([&] {
    const ThreadSetupReport none = apply_thread_settings("pinned", {0, {absent}});
    EXPECT_EQ(none.affinity.error, EINVAL);
    EXPECT_EQ(cpus_now(), allowed);  // unchanged
    EXPECT_NE(none.describe().find("thread pinned: cpus 1023 refused (EINVAL: none of them is available to this thread"),
              std::string::npos)
        << none.describe();

    // The kernel would pin to the CPU it has and drop the other silently; the report does not.
    const ThreadSetupReport partly = apply_thread_settings("pinned", {0, {allowed.front(), absent}});
    EXPECT_TRUE(partly.affinity.failed());
    EXPECT_EQ(partly.describe(), "thread pinned: cpus " + std::to_string(allowed.front()) +
                                     ",1023 refused (EINVAL: cpu 1023 not available, the thread runs on " +
                                     std::to_string(allowed.front()) + ")");

    const ThreadSetupReport negative = apply_thread_settings("pinned", {0, {-1}});
    EXPECT_EQ(negative.describe(), "thread pinned: cpus -1 refused (EINVAL: cpu -1 outside 0..1023)");
  });
}

TEST(MemoryLock, LocksWithCapIpcLock) {
  SKIP_WITHOUT_REAL_MLOCKALL();
  if (!has_capability(kCapIpcLock)) GTEST_SKIP() << "no CAP_IPC_LOCK: the refusal tests cover this process";
  const ChildResult child = run_in_child([] { return lock_memory().describe(); });
  ASSERT_EQ(child.exit_code, 0);
  EXPECT_EQ(child.output, "memory lock (mlockall MCL_CURRENT|MCL_FUTURE): locked");
}

TEST(MemoryLock, ALimitOfZeroIsRefusedNamingTheUnitSetting) {
  SKIP_WITHOUT_REAL_MLOCKALL();
  const ChildResult child = run_in_child([] {
    const std::string skip = lower_limit_and_drop_rights(RLIMIT_MEMLOCK, 0, kCapIpcLock);
    return skip.empty() ? lock_memory().describe() : skip;
  });
  ASSERT_EQ(child.exit_code, 0);
  if (child.output.rfind("SKIP", 0) == 0) GTEST_SKIP() << child.output;
  EXPECT_EQ(child.output,
            "memory lock (mlockall MCL_CURRENT|MCL_FUTURE) refused (EPERM: no CAP_IPC_LOCK and RLIMIT_MEMLOCK 0; the unit "
            "sets LimitMEMLOCK=infinity)");
}

TEST(MemoryLock, ALimitBelowWhatTheProcessMapsIsRefusedWithTheLimit) {
  SKIP_WITHOUT_REAL_MLOCKALL();
  const ChildResult child = run_in_child([] {
    const std::string skip = lower_limit_and_drop_rights(RLIMIT_MEMLOCK, 64 * 1024, kCapIpcLock);
    return skip.empty() ? lock_memory().describe() : skip;
  });
  ASSERT_EQ(child.exit_code, 0);
  if (child.output.rfind("SKIP", 0) == 0) GTEST_SKIP() << child.output;
  EXPECT_EQ(child.output,
            "memory lock (mlockall MCL_CURRENT|MCL_FUTURE) refused (ENOMEM: no CAP_IPC_LOCK and the process maps more "
            "than RLIMIT_MEMLOCK 64 KiB; the unit sets LimitMEMLOCK=infinity)");
}

}  // namespace
}  // namespace armap::daemon
