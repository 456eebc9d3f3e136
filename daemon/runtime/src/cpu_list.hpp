// CPU numbers as people write them (taskset, CPUAffinity=): "0-3,6".
#pragma once

#include <string>
#include <vector>

namespace armap::daemon::detail {

// Runs of consecutive numbers become "a-b"; the order given is kept. "none" for an empty list.
std::string cpu_list_text(const std::vector<int>& cpus);

}  // namespace armap::daemon::detail
