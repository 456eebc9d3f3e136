// Realtime set-up of the daemon's threads and memory, reported rather than thrown: a rig whose
// kernel or unit refuses SCHED_FIFO still records (with more jitter), so the daemon logs the
// report's one line and carries on. Under armapd.service the rights come from LimitRTPRIO= and
// LimitMEMLOCK=, not from capabilities (research/architecture.md section 4).
#pragma once

#include <string>
#include <vector>

namespace armap::daemon {

struct ThreadSettings {
  int rt_priority = 0;    // 0 = SCHED_OTHER; 1..99 = SCHED_FIFO at that priority
  std::vector<int> cpus;  // CPUs to pin the thread to; empty = keep the affinity it inherited
                          // (the process's, i.e. the unit's CPUAffinity=)
};

enum class StepStatus { kSkipped, kOk, kFailed };

// One system call's outcome.
struct SetupStep {
  StepStatus status = StepStatus::kSkipped;
  int error = 0;       // errno, when kFailed
  std::string reason;  // when kFailed: "EPERM: no CAP_SYS_NICE and RLIMIT_RTPRIO 0; ..."

  bool failed() const { return status == StepStatus::kFailed; }
};

struct ThreadSetupReport {
  std::string thread_name;
  ThreadSettings requested;
  SetupStep name;        // pthread_setname_np
  SetupStep scheduling;  // pthread_setschedparam: SCHED_FIFO, or SCHED_OTHER for priority 0
  SetupStep affinity;    // pthread_setaffinity_np; kSkipped when no CPUs were asked for

  bool ok() const { return !name.failed() && !scheduling.failed() && !affinity.failed(); }
  // One line: what was applied, or what was refused and why, e.g. "thread lidar_rx: SCHED_FIFO
  // priority 60 refused (EPERM: no CAP_SYS_NICE and RLIMIT_RTPRIO 0; the unit sets LimitRTPRIO=)".
  std::string describe() const;
};

// Applies the settings to the calling thread: its name (at most 15 bytes, the kernel's limit),
// its scheduling policy and its CPUs. Every step is tried, whatever the others did.
ThreadSetupReport apply_thread_settings(const std::string& thread_name, const ThreadSettings& settings);

struct MemoryLockReport {
  SetupStep lock;  // mlockall(MCL_CURRENT | MCL_FUTURE)

  bool ok() const { return !lock.failed(); }
  std::string describe() const;  // one line, as ThreadSetupReport::describe
};

// Locks every page the process has and will map, so a page fault never stalls a receive thread.
// MCL_FUTURE also locks (and so populates) each new thread's whole stack: create threads with the
// stack size they need.
MemoryLockReport lock_memory();

}  // namespace armap::daemon
