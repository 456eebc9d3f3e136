#include "armap/types/scan.hpp"

#include <gtest/gtest.h>

namespace armap {
namespace {

TEST(LidarMask, BitISelectsLidarIAndNoMaskReachesPast31) {
  EXPECT_TRUE(lidar_in_mask(1u, 0));
  EXPECT_FALSE(lidar_in_mask(1u, 1));
  EXPECT_TRUE(lidar_in_mask(2u, 1));
  EXPECT_TRUE(lidar_in_mask(3u, 0) && lidar_in_mask(3u, 1));
  EXPECT_TRUE(lidar_in_mask(0x80000000u, 31));
  EXPECT_FALSE(lidar_in_mask(0xFFFFFFFFu, 32));  // a shift by 32 would be undefined, not "selected"
  EXPECT_FALSE(lidar_in_mask(0xFFFFFFFFu, 255));
  EXPECT_FALSE(lidar_in_mask(0u, 0));
}

}  // namespace
}  // namespace armap
