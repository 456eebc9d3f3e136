// SpscRing on one thread: capacity rules, full and empty, the index wrap-around, in-place
// filling, and the lifetime of non-trivial items (constructed at push, destroyed at pop or with
// the ring). The two-thread behaviour is spsc_ring_stress_test's.
#include "armap/daemon/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace armap::daemon {
namespace {

TEST(SpscRing, RefusesACapacityThatIsNotAPowerOfTwo) {
  EXPECT_THROW(SpscRing<int>(0), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(3), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(1000), std::invalid_argument);
  EXPECT_EQ(SpscRing<int>(1).capacity(), 1U);
  EXPECT_EQ(SpscRing<int>(1024).capacity(), 1024U);
}

TEST(SpscRing, HoldsExactlyItsCapacityAndRefusesTheNext) {
  SpscRing<int> ring(8);
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(ring.try_push(i)) << i;
  EXPECT_EQ(ring.size_approx(), 8U);
  EXPECT_FALSE(ring.try_push(99));
  EXPECT_FALSE(ring.try_emplace_with([](int& slot) { slot = 100; }));
  const int* oldest = ring.front();
  ASSERT_NE(oldest, nullptr);
  EXPECT_EQ(*oldest, 0);  // the refused pushes changed nothing
  ring.pop();
  EXPECT_TRUE(ring.try_push(8));  // one slot freed, one push accepted
  EXPECT_FALSE(ring.try_push(9));
  for (int expected = 1; expected <= 8; ++expected) {
    const int* item = ring.front();
    ASSERT_NE(item, nullptr);
    EXPECT_EQ(*item, expected);
    ring.pop();
  }
  EXPECT_EQ(ring.front(), nullptr);
  EXPECT_EQ(ring.size_approx(), 0U);
}

TEST(SpscRing, CapacityOneAlternatesFullAndEmpty) {
  SpscRing<std::uint64_t> ring(1);
  for (std::uint64_t i = 0; i < 1000; ++i) {
    EXPECT_EQ(ring.front(), nullptr);
    ASSERT_TRUE(ring.try_push(i));
    EXPECT_FALSE(ring.try_push(i + 1));
    const std::uint64_t* item = ring.front();
    ASSERT_NE(item, nullptr);
    EXPECT_EQ(*item, i);
    ring.pop();
  }
}

TEST(SpscRing, CapacityTwoKeepsOrderAcrossTheWrap) {
  SpscRing<int> ring(2);
  int next_in = 0;
  int next_out = 0;
  // Pushes two, pops one, so the filled region slides across the two slots every step.
  ASSERT_TRUE(ring.try_push(next_in++));
  for (int step = 0; step < 1000; ++step) {
    ASSERT_TRUE(ring.try_push(next_in++));
    EXPECT_FALSE(ring.try_push(-1));
    const int* item = ring.front();
    ASSERT_NE(item, nullptr);
    EXPECT_EQ(*item, next_out++);
    ring.pop();
  }
  EXPECT_EQ(ring.size_approx(), 1U);
}

TEST(SpscRing, WrapsAroundManyTimesInOrder) {
  SpscRing<std::uint32_t> ring(16);
  std::uint32_t next_in = 0;
  std::uint32_t next_out = 0;
  // Batches of varying size, so every slot is seen at every fill level; 100000 items = 6250 laps.
  for (std::uint32_t round = 0; next_in < 100000; ++round) {
    const std::uint32_t batch = 1 + round % 16;
    for (std::uint32_t i = 0; i < batch; ++i) ASSERT_TRUE(ring.try_push(next_in++));
    while (const std::uint32_t* item = ring.front()) {
      ASSERT_EQ(*item, next_out++);
      ring.pop();
    }
  }
  EXPECT_EQ(next_out, next_in);
}

// A consumer that counts what it was given may pop without asking front() each time.
TEST(SpscRing, PopsWithoutFrontWhenTheConsumerKnowsTheCount) {
  SpscRing<int> ring(4);
  for (int lap = 0; lap < 100; ++lap) {
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(ring.try_push(lap * 3 + i));
    ring.pop();
    ring.pop();
    const int* last = ring.front();
    ASSERT_NE(last, nullptr);
    EXPECT_EQ(*last, lap * 3 + 2);
    ring.pop();
    EXPECT_EQ(ring.front(), nullptr);
  }
}

struct Datagram {
  std::uint16_t size;
  std::array<std::uint8_t, 1600> bytes;
};

TEST(SpscRing, EmplaceWithFillsTheSlotTheConsumerReads) {
  SpscRing<Datagram> ring(4);
  const std::uint8_t* filled_at = nullptr;
  ASSERT_TRUE(ring.try_emplace_with([&](Datagram& slot) {
    slot.size = 3;
    slot.bytes[0] = 0xAB;
    slot.bytes[2] = 0xCD;
    filled_at = slot.bytes.data();
  }));
  Datagram* front = ring.front();
  ASSERT_NE(front, nullptr);
  EXPECT_EQ(front->bytes.data(), filled_at);  // the same memory: nothing was copied
  EXPECT_EQ(front->size, 3);
  EXPECT_EQ(front->bytes[0], 0xAB);
  EXPECT_EQ(front->bytes[2], 0xCD);
}

// Counts its live instances, so a missing or doubled destructor call shows as a wrong count.
struct Tracked {
  static inline int live = 0;
  int value = 0;
  Tracked() { ++live; }
  explicit Tracked(int v) : value(v) { ++live; }
  Tracked(const Tracked& other) : value(other.value) { ++live; }
  Tracked(Tracked&& other) noexcept : value(other.value) { ++live; }
  Tracked& operator=(const Tracked&) = default;
  Tracked& operator=(Tracked&&) = default;
  ~Tracked() { --live; }
};

TEST(SpscRing, ConstructsAtPushDestroysAtPopAndWithTheRing) {
  Tracked::live = 0;
  {
    SpscRing<Tracked> ring(8);
    EXPECT_EQ(Tracked::live, 0);  // the storage holds no object before a push
    const Tracked item(5);
    ASSERT_TRUE(ring.try_push(item));
    ASSERT_TRUE(ring.try_push(Tracked(6)));
    ASSERT_TRUE(ring.try_emplace_with([](Tracked& t) { t.value = 7; }));
    EXPECT_EQ(Tracked::live, 4);  // three in the ring, `item`
    ring.pop();
    EXPECT_EQ(Tracked::live, 3);
    const Tracked* oldest = ring.front();
    ASSERT_NE(oldest, nullptr);
    EXPECT_EQ(oldest->value, 6);
    for (int i = 0; i < 20; ++i) {  // a few laps more
      ASSERT_TRUE(ring.try_push(Tracked(i)));
      ring.pop();
    }
    EXPECT_EQ(Tracked::live, 3);
  }
  EXPECT_EQ(Tracked::live, 0);  // the ring destroyed the two it still held
}

TEST(SpscRing, PopReleasesTheItemsResourcesAtOnce) {
  SpscRing<std::shared_ptr<std::string>> ring(4);
  auto text = std::make_shared<std::string>("datagram");
  ASSERT_TRUE(ring.try_push(text));
  EXPECT_EQ(text.use_count(), 2);
  ring.pop();
  EXPECT_EQ(text.use_count(), 1);
}

TEST(SpscRing, AFillThatThrowsPublishesNothingAndLeaksNothing) {
  Tracked::live = 0;
  SpscRing<Tracked> ring(2);
  EXPECT_THROW(ring.try_emplace_with([](Tracked&) { throw std::runtime_error("recv failed"); }), std::runtime_error);
  EXPECT_EQ(Tracked::live, 0);
  EXPECT_EQ(ring.front(), nullptr);
  EXPECT_TRUE(ring.try_push(Tracked(1)));
  EXPECT_TRUE(ring.try_push(Tracked(2)));  // the thrown fill did not take a slot
}

TEST(SpscRing, IndicesSitOnSeparateFalseSharingRanges) {
  EXPECT_EQ(alignof(SpscRing<int>), kFalseSharingRange);
  EXPECT_GE(sizeof(SpscRing<int>), 3 * kFalseSharingRange);  // read-only part, producer, consumer
}

}  // namespace
}  // namespace armap::daemon
