// The lens model for an image's depth map (lens_depth_maps.hpp): the rig's lens scaled to a
// smaller still, a crop refused. (The image's size: io::read_jpeg_size, tests/core/io/jpeg_test.)
#include <gtest/gtest.h>

#include "armap/mapping/lens_depth_maps.hpp"

namespace armap::mapping {
namespace {

TEST(LensAtSize, ScalesThePixelQuantitiesOnly) {
  config::LensConfig lens;
  lens.width = 2304;
  lens.height = 3840;
  lens.intrinsics = {930.0, 930.0, 1152.0, 1920.0, 0.02, -0.01, 0.003, -0.0005};
  const auto quarter = lens_at_size(lens, 576, 960);
  ASSERT_TRUE(quarter);
  EXPECT_DOUBLE_EQ(quarter->fx, 232.5);
  EXPECT_DOUBLE_EQ(quarter->cy, 480.0);
  EXPECT_DOUBLE_EQ(quarter->k2, -0.01);
  const auto full = lens_at_size(lens, 2304, 3840);
  ASSERT_TRUE(full);
  EXPECT_DOUBLE_EQ(full->fx, 930.0);
  EXPECT_FALSE(lens_at_size(lens, 2304, 2304));  // a crop, not a scale
  EXPECT_FALSE(lens_at_size(lens, 0, 0));
}

}  // namespace
}  // namespace armap::mapping
