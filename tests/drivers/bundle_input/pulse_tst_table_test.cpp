#include "armap/bundle_input/pulse_tst_table.hpp"

#include <gtest/gtest.h>

namespace armap::bundle_input {
namespace {

TEST(PulseTstTable, DatedPulsesComeBackExactly) {
  PulseTstTable t(100);
  EXPECT_FALSE(t.tst_of(5));
  t.add(10, 1'000'000);
  t.add(11, 1'010'000);
  const auto a = t.tst_of(11);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->tst_us, 1'010'000);
  EXPECT_TRUE(a->dated);
}

TEST(PulseTstTable, LostPulsesLieWholePeriodsFromTheNearestDatedOne) {
  PulseTstTable t(100);
  t.add(10, 1'000'000);
  t.add(20, 1'100'000);
  const auto between = t.tst_of(13);
  ASSERT_TRUE(between);
  EXPECT_EQ(between->tst_us, 1'030'000);
  EXPECT_FALSE(between->dated);
  EXPECT_EQ(t.tst_of(25)->tst_us, 1'150'000);
  EXPECT_EQ(t.tst_of(7)->tst_us, 970'000);  // before the first dated pulse: counted back from it
}

TEST(PulseTstTable, SequenceGoingBackStartsOver) {
  PulseTstTable t(100);
  t.add(100, 5'000'000);
  t.add(3, 9'000'000);  // time-server restart
  EXPECT_EQ(t.tst_of(4)->tst_us, 9'010'000);
}

TEST(PulseTstTable, KeepsABoundedWindow) {
  PulseTstTable t(100, 4);
  for (std::uint64_t s = 0; s < 100; ++s) t.add(s, static_cast<TstUs>(s) * 10'000);
  EXPECT_EQ(t.tst_of(0)->tst_us, 0);  // extrapolated from the oldest kept entry, still on the grid
  EXPECT_FALSE(t.tst_of(0)->dated);
  EXPECT_THROW(PulseTstTable(0), std::invalid_argument);
}

}  // namespace
}  // namespace armap::bundle_input
