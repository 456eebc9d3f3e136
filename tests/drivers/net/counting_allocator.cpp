// Global operator new replaced by a counting one for net_allocation_test: "no allocation per
// datagram after construction" is a property of the whole call, library internals included, so it
// is measured, not assumed. Its own translation unit so no malloc/free pair is inlined away.
#include <cstdint>
#include <cstdlib>
#include <new>

namespace armap::net::test {
std::uint64_t g_allocations = 0;
}

void* operator new(std::size_t n) {
  ++armap::net::test::g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
