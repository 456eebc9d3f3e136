// A global operator new that counts (linked into the allocation test and the benchmark). In its
// own translation unit so the compiler never sees new and free together (-Wmismatched-new-delete).
#pragma once

#include <cstdint>

namespace armap::robosense::test {

// Heap allocations through operator new / new[] since the program started.
std::uint64_t allocation_count();

}  // namespace armap::robosense::test
