// What the calling thread may do, read when a system call was refused, so the report can say why
// (a missing capability, a resource limit) instead of only the errno.
#pragma once

#include <sys/resource.h>

#include <string>

namespace armap::daemon::detail {

// Whether `capability` (CAP_SYS_NICE, CAP_IPC_LOCK, ...) is in the calling thread's effective set.
bool has_effective_capability(int capability);

// The soft limit of `resource` (RLIMIT_RTPRIO, RLIMIT_MEMLOCK), RLIM_INFINITY when unreadable.
rlim_t soft_limit(int resource);

// "EPERM" for EPERM; "errno 1234" for a number the C library has no name for.
std::string errno_name(int error);

}  // namespace armap::daemon::detail
