// A bounded lock-free queue between exactly one producer thread and one consumer thread: the
// hand-off between the daemon's receive threads and the stages behind them. Modelled on
// rigtorp/SPSCQueue (research/architecture.md section 2): free-running indices, each side keeping
// a cached copy of the other's index so the shared cache line is read only when the cached value
// says full (producer) or empty (consumer).
//
// The storage is allocated once, in the constructor; pushing and popping never allocate. A slot
// holds a constructed T only between its push and its pop, so a popped value's resources are
// released at pop().
//
// Two producers or two consumers on one ring are a data race that loses items silently in an
// optimised build (research/architecture.md section 2); the TSan build of spsc_ring_stress_test
// is the check that catches it.
#pragma once

#include <atomic>
#include <cassert>
#include <cstddef>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace armap::daemon {

// 128, not 64: x86 prefetches cache lines in adjacent pairs, so two indices 64 bytes apart still
// interfere (folly's kFalseSharingRange, folly/detail/CacheLocality.h). A constant rather than
// std::hardware_destructive_interference_size, which GCC 12 warns about (-Winterference-size)
// because it may differ between the compilers of one program.
inline constexpr std::size_t kFalseSharingRange = 128;

template <class T>
class SpscRing {
 public:
  // capacity: a power of two >= 1 (the ring holds exactly that many items). Throws
  // std::invalid_argument otherwise.
  explicit SpscRing(std::size_t capacity) : mask_(checked_capacity(capacity) - 1), slots_(allocate(capacity)) {}

  ~SpscRing() {
    while (front() != nullptr) pop();
    // The unsized form: clang 14 has no sized deallocation without -fsized-deallocation.
    ::operator delete(slots_, std::align_val_t{kFalseSharingRange});
  }

  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer. False when the ring is full: nothing is constructed and `value` is left as it was
  // (not moved from), so the caller may retry or count a drop.
  bool try_push(const T& value) {
    return try_emplace_slot([&](void* slot) { ::new (slot) T(value); });
  }
  bool try_push(T&& value) {
    return try_emplace_slot([&](void* slot) { ::new (slot) T(std::move(value)); });
  }

  // Producer. Default-constructs T in the next free slot and lets fill(T&) write it in place, so a
  // big slot (a 1.6 KB datagram) is written once, where the consumer will read it. False, without
  // calling fill, when the ring is full. If fill throws, the slot is destroyed and not published.
  template <class F>
    requires std::is_default_constructible_v<T> && std::is_invocable_v<F, T&>
  bool try_emplace_with(F&& fill) {
    return try_emplace_slot([&](void* slot) {
      // Default-initialisation: a trivial T (a byte array) is not zeroed first.
      T* item = ::new (slot) T;
      try {
        std::forward<F>(fill)(*item);
      } catch (...) {
        item->~T();
        throw;
      }
    });
  }

  // Consumer. The oldest item, or nullptr when the ring is empty. Valid until pop().
  T* front() noexcept {
    const std::size_t head = consumer_.head.load(std::memory_order_relaxed);
    // >=, not ==: a consumer that popped without asking front() first (it knew the ring held
    // items) has moved head past the cached tail; the cache must be refreshed then too.
    if (head >= consumer_.tail_cache) {
      consumer_.tail_cache = producer_.tail.load(std::memory_order_acquire);
      if (head == consumer_.tail_cache) return nullptr;
    }
    return slot(head);
  }

  // Consumer. Destroys the oldest item and frees its slot. The ring must hold one: front() was
  // non-null, or the consumer knows it from its own count.
  void pop() noexcept {
    const std::size_t head = consumer_.head.load(std::memory_order_relaxed);
    assert(head != producer_.tail.load(std::memory_order_acquire) && "pop() on an empty SpscRing");
    slot(head)->~T();
    consumer_.head.store(head + 1, std::memory_order_release);
  }

  // Any thread. Exact from the producer or the consumer when the other side is idle; otherwise a
  // value the ring held at some instant close to the call (never above capacity()).
  std::size_t size_approx() const noexcept {
    // head before tail: tail only grows, so tail read later is never behind head read earlier.
    const std::size_t head = consumer_.head.load(std::memory_order_acquire);
    const std::size_t tail = producer_.tail.load(std::memory_order_acquire);
    const std::size_t size = tail - head;
    return size > capacity() ? capacity() : size;
  }

  std::size_t capacity() const noexcept { return mask_ + 1; }

 private:
  static std::size_t checked_capacity(std::size_t capacity) {
    if (capacity == 0 || (capacity & (capacity - 1)) != 0) {
      throw std::invalid_argument("SpscRing: capacity " + std::to_string(capacity) + " is not a power of two >= 1");
    }
    return capacity;
  }

  // Whole false-sharing ranges, aligned to one: no other allocation shares a line with a slot.
  static std::size_t storage_bytes(std::size_t capacity) {
    const std::size_t bytes = capacity * sizeof(T);
    return (bytes + kFalseSharingRange - 1) / kFalseSharingRange * kFalseSharingRange;
  }

  static T* allocate(std::size_t capacity) {
    return static_cast<T*>(::operator new(storage_bytes(capacity), std::align_val_t{kFalseSharingRange}));
  }

  T* slot(std::size_t index) const noexcept { return std::launder(slots_ + (index & mask_)); }

  template <class Construct>
  bool try_emplace_slot(Construct&& construct) {
    const std::size_t tail = producer_.tail.load(std::memory_order_relaxed);
    if (tail - producer_.head_cache == capacity()) {
      producer_.head_cache = consumer_.head.load(std::memory_order_acquire);
      if (tail - producer_.head_cache == capacity()) return false;
    }
    construct(static_cast<void*>(slots_ + (tail & mask_)));
    producer_.tail.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Read by both sides, written by neither after construction.
  alignas(kFalseSharingRange) const std::size_t mask_;
  T* const slots_;

  // Written by the producer only. Indices run free (2^64 items never wrap); the slot is index & mask_.
  struct alignas(kFalseSharingRange) ProducerSide {
    std::atomic<std::size_t> tail{0};  // the next slot to fill
    std::size_t head_cache = 0;        // the consumer's head as the producer last read it
  } producer_;

  // Written by the consumer only.
  struct alignas(kFalseSharingRange) ConsumerSide {
    std::atomic<std::size_t> head{0};  // the oldest filled slot
    std::size_t tail_cache = 0;        // the producer's tail as the consumer last read it
  } consumer_;
};

}  // namespace armap::daemon
