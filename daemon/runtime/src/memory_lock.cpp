#include <linux/capability.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "armap/daemon/thread_setup.hpp"
#include "process_rights.hpp"

namespace armap::daemon {
namespace {

std::string bytes_text(rlim_t bytes) {
  if (bytes == RLIM_INFINITY) return "unlimited";
  constexpr rlim_t kKiB = 1024;
  if (bytes != 0 && bytes % (kKiB * kKiB) == 0) return std::to_string(bytes / (kKiB * kKiB)) + " MiB";
  if (bytes != 0 && bytes % kKiB == 0) return std::to_string(bytes / kKiB) + " KiB";
  return std::to_string(bytes) + " bytes";
}

// mlockall(2): EPERM when RLIMIT_MEMLOCK is 0 without CAP_IPC_LOCK, ENOMEM when the process maps
// more than the limit.
std::string explain_lock_refusal(int error) {
  const bool capable = detail::has_effective_capability(CAP_IPC_LOCK);
  const std::string limit = bytes_text(detail::soft_limit(RLIMIT_MEMLOCK));
  if (!capable && error == EPERM) return "EPERM: no CAP_IPC_LOCK and RLIMIT_MEMLOCK 0; the unit sets LimitMEMLOCK=infinity";
  if (!capable && error == ENOMEM) {
    return "ENOMEM: no CAP_IPC_LOCK and the process maps more than RLIMIT_MEMLOCK " + limit + "; the unit sets LimitMEMLOCK=infinity";
  }
  return detail::errno_name(error) + ": " + std::strerror(error);
}

}  // namespace

MemoryLockReport lock_memory() {
  MemoryLockReport report;
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    report.lock.status = StepStatus::kOk;
    return report;
  }
  const int error = errno;
  report.lock = {StepStatus::kFailed, error, explain_lock_refusal(error)};
  return report;
}

std::string MemoryLockReport::describe() const {
  const std::string what = "memory lock (mlockall MCL_CURRENT|MCL_FUTURE)";
  return lock.failed() ? what + " refused (" + lock.reason + ")" : what + ": locked";
}

}  // namespace armap::daemon
