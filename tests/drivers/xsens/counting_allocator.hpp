// Global operator new/delete replaced by counting versions (counting_allocator.cpp, its own
// translation unit so the compiler never inlines a malloc/free pair into callers).
#pragma once

#include <cstdint>

namespace armap::xsens::testing {
std::uint64_t allocation_count();
}
