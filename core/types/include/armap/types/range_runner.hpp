// The caller's threads for a core algorithm's independent pieces, without core owning a thread
// (docs/ARCHITECTURE.md "Threads"): run(n, f) calls f(begin, end) on sub-ranges that cover [0, n)
// exactly once, in any order, on any of the caller's threads, and returns when all are done. An
// empty runner means the algorithm runs f(0, n) itself. Every user writes each index's result into
// its own slot, so the output is the same however the runner splits the range.
#pragma once

#include <cstddef>
#include <functional>

namespace armap {

using RangeRunner = std::function<void(std::size_t n, const std::function<void(std::size_t begin, std::size_t end)>& f)>;

}  // namespace armap
