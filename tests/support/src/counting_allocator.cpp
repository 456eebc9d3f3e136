#include "armap/test/counting_allocator.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::uint64_t> g_allocations{0};
thread_local std::uint64_t t_allocations = 0;
}

namespace armap::test {
std::uint64_t allocation_count() { return g_allocations.load(std::memory_order_relaxed); }
std::uint64_t thread_allocation_count() { return t_allocations; }
}  // namespace armap::test

// new[] and the nothrow forms call this one, so every operator new counts once. The nothrow forms
// are replaced too although libstdc++'s defaults would call this one: under ASan its runtime
// supplies them, and memory from its nothrow new freed by this file's delete is a mismatch
// (std::stable_sort's temporary buffer is allocated that way; ASan found it).
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  ++t_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return operator new(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& tag) noexcept { return operator new(n, tag); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
