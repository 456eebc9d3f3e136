#include "armap/daemon/thread_setup.hpp"

#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "cpu_list.hpp"
#include "process_rights.hpp"

namespace armap::daemon {
namespace {

SetupStep ok_step() { return {StepStatus::kOk, 0, {}}; }

SetupStep failed_step(int error, std::string reason) { return {StepStatus::kFailed, error, std::move(reason)}; }

SetupStep failed_with_strerror(int error) { return failed_step(error, detail::errno_name(error) + ": " + std::strerror(error)); }

SetupStep set_name(const std::string& name) {
  const int rc = ::pthread_setname_np(::pthread_self(), name.c_str());
  if (rc == 0) return ok_step();
  if (rc == ERANGE) return failed_step(rc, "ERANGE: a thread name is at most 15 bytes, '" + name + "' has " + std::to_string(name.size()));
  return failed_with_strerror(rc);
}

std::string policy_text(int priority) {
  return priority == 0 ? std::string("SCHED_OTHER") : "SCHED_FIFO priority " + std::to_string(priority);
}

// Why the kernel said no, from what the thread holds (sched(7): an unprivileged thread may take
// SCHED_FIFO up to its RLIMIT_RTPRIO).
std::string explain_scheduling_refusal(int error, int priority) {
  if (error == EINVAL) {
    return "EINVAL: priority " + std::to_string(priority) + " outside 0 (SCHED_OTHER) and " +
           std::to_string(::sched_get_priority_min(SCHED_FIFO)) + ".." + std::to_string(::sched_get_priority_max(SCHED_FIFO)) +
           " (SCHED_FIFO)";
  }
  if (error != EPERM) return detail::errno_name(error) + ": " + std::strerror(error);
  const bool capable = detail::has_effective_capability(CAP_SYS_NICE);
  const rlim_t limit = detail::soft_limit(RLIMIT_RTPRIO);
  if (!capable && limit < static_cast<rlim_t>(priority)) {
    const std::string limit_text = limit == 0 ? "0" : std::to_string(limit) + " < " + std::to_string(priority);
    return "EPERM: no CAP_SYS_NICE and RLIMIT_RTPRIO " + limit_text + "; the unit sets LimitRTPRIO=";
  }
  // The rights are there, so the refusal is the kernel's realtime group scheduling (systemd#329).
  return std::string("EPERM although ") + (capable ? "CAP_SYS_NICE is held" : "RLIMIT_RTPRIO allows it") +
         ": a kernel with CONFIG_RT_GROUP_SCHED gives this cgroup no realtime runtime";
}

SetupStep set_scheduling(int priority) {
  sched_param param{};
  param.sched_priority = priority;
  const int rc = ::pthread_setschedparam(::pthread_self(), priority == 0 ? SCHED_OTHER : SCHED_FIFO, &param);
  if (rc == 0) return ok_step();
  return failed_step(rc, explain_scheduling_refusal(rc, priority));
}

std::vector<int> cpus_of_this_thread() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::pthread_getaffinity_np(::pthread_self(), sizeof set, &set) != 0) return {};
  std::vector<int> cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
  }
  return cpus;
}

SetupStep set_affinity(const std::vector<int>& cpus) {
  if (cpus.empty()) return {};
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int cpu : cpus) {
    if (cpu < 0 || cpu >= CPU_SETSIZE) {
      return failed_step(EINVAL, "EINVAL: cpu " + std::to_string(cpu) + " outside 0.." + std::to_string(CPU_SETSIZE - 1));
    }
    CPU_SET(cpu, &set);
  }
  const int rc = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
  if (rc == EINVAL) {
    return failed_step(rc, "EINVAL: none of them is available to this thread, which may run on " +
                               detail::cpu_list_text(cpus_of_this_thread()));
  }
  if (rc != 0) return failed_with_strerror(rc);
  // The kernel keeps the requested CPUs it has and drops the others without an error: say so.
  const std::vector<int> actual = cpus_of_this_thread();
  std::vector<int> missing;
  for (const int cpu : cpus) {
    if (std::find(actual.begin(), actual.end(), cpu) == actual.end()) missing.push_back(cpu);
  }
  if (!missing.empty()) {
    return failed_step(EINVAL, "EINVAL: cpu " + detail::cpu_list_text(missing) + " not available, the thread runs on " +
                                   detail::cpu_list_text(actual));
  }
  return ok_step();
}

}  // namespace

ThreadSetupReport apply_thread_settings(const std::string& thread_name, const ThreadSettings& settings) {
  ThreadSetupReport report;
  report.thread_name = thread_name;
  report.requested = settings;
  report.name = set_name(thread_name);
  report.scheduling = set_scheduling(settings.rt_priority);
  report.affinity = set_affinity(settings.cpus);
  return report;
}

std::string ThreadSetupReport::describe() const {
  const std::string cpus_text = requested.cpus.empty() ? std::string("inherited cpus") : "cpus " + detail::cpu_list_text(requested.cpus);
  std::vector<std::string> refused;
  if (name.failed()) refused.push_back("name refused (" + name.reason + ")");
  if (scheduling.failed()) refused.push_back(policy_text(requested.rt_priority) + " refused (" + scheduling.reason + ")");
  if (affinity.failed()) refused.push_back(cpus_text + " refused (" + affinity.reason + ")");
  std::string line = "thread " + thread_name + ": ";
  if (refused.empty()) return line + policy_text(requested.rt_priority) + ", " + cpus_text;
  for (std::size_t i = 0; i < refused.size(); ++i) line += (i == 0 ? "" : "; ") + refused[i];
  return line;
}

}  // namespace armap::daemon
