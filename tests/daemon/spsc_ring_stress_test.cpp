// SpscRing between two threads: millions of items carrying a sequence number and a checksum of
// their payload; the consumer checks order (no loss, no duplicate) and that every payload arrived
// whole, and folds each item into a digest. The same workload through the mutex + deque reference
// queue, and computed on one thread, must give the same digest. Run it under TSan too
// (-DARMAP_SANITIZER=thread, ctest -L tsan): a missing acquire/release shows there as a race even
// when the x86 build happens to pass.
#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>

#include "armap/daemon/spsc_ring.hpp"
#include "mutex_queue.hpp"

namespace armap::daemon {
namespace {

#if defined(__SANITIZE_THREAD__)
constexpr bool kUnderTsan = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
constexpr bool kUnderTsan = true;
#else
constexpr bool kUnderTsan = false;
#endif
#else
constexpr bool kUnderTsan = false;
#endif
// TSan runs ~10x slower; fewer items keep the test within seconds and still wrap the ring
// thousands of times.
constexpr std::uint64_t kScale = kUnderTsan ? 8 : 1;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// FNV-1a over 64-bit words: one multiply per 8 bytes.
std::uint64_t fold(std::uint64_t hash, std::uint64_t word) { return (hash ^ word) * 0x100000001B3ULL; }
constexpr std::uint64_t kFnvBasis = 0xCBF29CE484222325ULL;

template <std::size_t Bytes>
struct Item {
  static constexpr std::size_t kWords = (Bytes - 16) / 8;
  std::uint64_t sequence;
  std::uint64_t checksum;  // of payload
  std::array<std::uint64_t, kWords> payload;
};
static_assert(sizeof(Item<64>) == 64);
static_assert(sizeof(Item<1600>) == 1600);

template <std::size_t Bytes>
void fill_item(Item<Bytes>& item, std::uint64_t sequence) {
  std::uint64_t checksum = kFnvBasis;
  for (std::size_t i = 0; i < item.payload.size(); ++i) {
    item.payload[i] = splitmix64(sequence * 1024 + i);
    checksum = fold(checksum, item.payload[i]);
  }
  item.sequence = sequence;
  item.checksum = checksum;
}

struct Outcome {
  std::uint64_t received = 0;
  std::uint64_t out_of_order = 0;  // sequence not the one expected: a loss, a duplicate, a reorder
  std::uint64_t torn = 0;          // payload that does not match its checksum
  std::uint64_t digest = kFnvBasis;
};

// What the consumer must see: the digest of items 0..count-1, computed on one thread.
template <std::size_t Bytes>
std::uint64_t expected_digest(std::uint64_t count) {
  Item<Bytes> item{};
  std::uint64_t digest = kFnvBasis;
  for (std::uint64_t s = 0; s < count; ++s) {
    fill_item(item, s);
    digest = fold(fold(digest, item.sequence), item.checksum);
  }
  return digest;
}

// Producer on its own thread, filling each slot in place; consumer on this one.
template <std::size_t Bytes, class Queue>
Outcome run_through(Queue& queue, std::uint64_t count) {
  std::thread producer([&] {
    for (std::uint64_t s = 0; s < count; ++s) {
      while (!queue.try_emplace_with([&](Item<Bytes>& slot) { fill_item(slot, s); })) std::this_thread::yield();
    }
  });
  Outcome outcome;
  while (outcome.received < count) {
    Item<Bytes>* item = queue.front();
    if (item == nullptr) {
      std::this_thread::yield();
      continue;
    }
    if (item->sequence != outcome.received) ++outcome.out_of_order;
    std::uint64_t checksum = kFnvBasis;
    for (const std::uint64_t word : item->payload) checksum = fold(checksum, word);
    if (checksum != item->checksum) ++outcome.torn;
    outcome.digest = fold(fold(outcome.digest, item->sequence), item->checksum);
    ++outcome.received;
    queue.pop();
  }
  producer.join();
  return outcome;
}

template <std::size_t Bytes>
void expect_ring_matches_reference(std::size_t capacity, std::uint64_t count) {
  const std::uint64_t expected = expected_digest<Bytes>(count);

  SpscRing<Item<Bytes>> ring(capacity);
  const Outcome through_ring = run_through<Bytes>(ring, count);
  EXPECT_EQ(through_ring.out_of_order, 0U);
  EXPECT_EQ(through_ring.torn, 0U);
  EXPECT_EQ(through_ring.digest, expected);
  EXPECT_EQ(ring.front(), nullptr);  // nothing left over, nothing extra

  test::MutexQueue<Item<Bytes>> reference(capacity);
  const Outcome through_reference = run_through<Bytes>(reference, count);
  EXPECT_EQ(through_reference.out_of_order, 0U);
  EXPECT_EQ(through_reference.torn, 0U);
  EXPECT_EQ(through_reference.digest, through_ring.digest);
}

TEST(SpscRingStress, FourMillionSmallItemsArriveInOrderWhole) {
  expect_ring_matches_reference<64>(1024, 4'000'000 / kScale);
}

TEST(SpscRingStress, DatagramSizedSlotsArriveInOrderWhole) {
  expect_ring_matches_reference<1600>(256, 200'000 / kScale);
}

// Capacity 2: the producer and the consumer meet at full and at empty almost every item.
TEST(SpscRingStress, ATwoSlotRingHandsOverEveryItem) {
  expect_ring_matches_reference<64>(2, 100'000 / kScale);
}

// Moves in through try_push: a non-trivial item (a heap-allocated string, longer than the small-
// string buffer) whose allocation is made by the producer and freed by the consumer at pop().
TEST(SpscRingStress, TryPushMovesHeapItemsAcross) {
  constexpr std::uint64_t kCount = 1'000'000 / kScale;
  const auto text_of = [](std::uint64_t s) { return "datagram-" + std::to_string(splitmix64(s)) + "-payload"; };
  SpscRing<std::string> ring(64);
  std::thread producer([&] {
    for (std::uint64_t s = 0; s < kCount; ++s) {
      std::string text = text_of(s);
      while (!ring.try_push(std::move(text))) std::this_thread::yield();
    }
  });
  std::uint64_t received = 0;
  std::uint64_t wrong = 0;
  while (received < kCount) {
    const std::string* text = ring.front();
    if (text == nullptr) {
      std::this_thread::yield();
      continue;
    }
    if (*text != text_of(received)) ++wrong;
    ++received;
    ring.pop();
  }
  producer.join();
  EXPECT_EQ(wrong, 0U);
}

}  // namespace
}  // namespace armap::daemon
