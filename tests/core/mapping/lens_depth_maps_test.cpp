// The lens images' sizes and models for their depth maps (lens_depth_maps.hpp): the frame header
// of a JPEG found past other segments, hostile bytes refused, and the rig's lens scaled to a
// smaller still.
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "armap/mapping/lens_depth_maps.hpp"

namespace armap::mapping {
namespace {

// SOI, an APP0 segment of 16 bytes, then a baseline frame header of width x height.
std::vector<std::uint8_t> jpeg_head(int width, int height, std::uint8_t sof = 0xC0) {
  std::vector<std::uint8_t> b = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x10};
  b.insert(b.end(), 14, 0x00);
  b.insert(b.end(), {0xFF, 0xC4, 0x00, 0x04, 0x00, 0x00});  // a DHT before the frame: not a frame header
  b.insert(b.end(), {0xFF, sof, 0x00, 0x11, 0x08, static_cast<std::uint8_t>(height >> 8), static_cast<std::uint8_t>(height & 0xFF),
                     static_cast<std::uint8_t>(width >> 8), static_cast<std::uint8_t>(width & 0xFF), 0x03});
  return b;
}

TEST(JpegSize, ReadsTheFrameHeaderPastOtherSegments) {
  const auto size = jpeg_size(jpeg_head(2304, 3840));
  ASSERT_TRUE(size);
  EXPECT_EQ(size->first, 2304);
  EXPECT_EQ(size->second, 3840);
  const auto progressive = jpeg_size(jpeg_head(576, 960, 0xC2));
  ASSERT_TRUE(progressive);
  EXPECT_EQ(progressive->first, 576);
}

TEST(JpegSize, RefusesWhatIsNoJpegOrIsCut) {
  EXPECT_FALSE(jpeg_size({}));
  EXPECT_FALSE(jpeg_size(std::vector<std::uint8_t>{0x89, 'P', 'N', 'G'}));
  std::vector<std::uint8_t> cut = jpeg_head(2304, 3840);
  cut.resize(cut.size() - 3);
  EXPECT_FALSE(jpeg_size(cut));
  std::vector<std::uint8_t> junk = jpeg_head(2304, 3840);
  junk[20] = 0x12;  // where the next marker should start
  EXPECT_FALSE(jpeg_size(junk));
  EXPECT_FALSE(jpeg_size(jpeg_head(0, 3840)));
  std::vector<std::uint8_t> scan_first = {0xFF, 0xD8, 0xFF, 0xDA, 0x00, 0x08, 0, 0, 0, 0, 0, 0};
  EXPECT_FALSE(jpeg_size(scan_first));
  EXPECT_FALSE(jpeg_file_size("/nonexistent/lens0.jpg"));
}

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
