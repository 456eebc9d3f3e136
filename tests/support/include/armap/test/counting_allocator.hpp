// A global operator new/delete replaced by counting versions, for the tests and benchmarks that
// measure "no allocation per packet/message" over the whole call, library internals included.
// Only binaries linked with armap_test_counting_allocator have it. The definitions live in their
// own translation unit so the compiler never sees a new and a free together
// (-Wmismatched-new-delete) nor inlines a malloc/free pair away.
#pragma once

#include <cstdint>

namespace armap::test {

// Heap allocations through operator new / new[] since the program started.
std::uint64_t allocation_count();
// Those made by the calling thread: what a stage's own path allocates while other threads of the
// process (a background solve) allocate as they please.
std::uint64_t thread_allocation_count();

}  // namespace armap::test
