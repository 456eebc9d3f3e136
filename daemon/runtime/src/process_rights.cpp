#include "process_rights.hpp"

#include <linux/capability.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstring>

namespace armap::daemon::detail {

bool has_effective_capability(int capability) {
  // capget(2) directly: the only libcap call needed, and libcap is not otherwise a dependency.
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3]{};
  if (::syscall(SYS_capget, &header, data) != 0) return false;
  const auto word = static_cast<unsigned>(capability) / 32U;
  const auto bit = static_cast<unsigned>(capability) % 32U;
  return word < _LINUX_CAPABILITY_U32S_3 && (data[word].effective & (1U << bit)) != 0;
}

rlim_t soft_limit(int resource) {
  rlimit limit{};
  if (::getrlimit(resource, &limit) != 0) return RLIM_INFINITY;
  return limit.rlim_cur;
}

std::string errno_name(int error) {
  const char* name = ::strerrorname_np(error);
  return name != nullptr ? std::string(name) : "errno " + std::to_string(error);
}

}  // namespace armap::daemon::detail
