// Image, colour maps, lines and the font: the primitives the pictures are built from.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "armap/render/colour_map.hpp"
#include "armap/render/image.hpp"
#include "armap/render/raster.hpp"

namespace armap::render {
namespace {

int count(const Image& im, Rgb c) {
  int n = 0;
  for (int y = 0; y < im.height(); ++y) {
    for (int x = 0; x < im.width(); ++x) n += im.at(x, y) == c;
  }
  return n;
}

TEST(Image, StartsAsTheBackgroundAndStoresRowsTopToBottom) {
  Image im(3, 2, Rgb{1, 2, 3});
  EXPECT_EQ(im.pixels().size(), 18u);
  EXPECT_EQ(count(im, Rgb{1, 2, 3}), 6);
  im.set(2, 1, Rgb{9, 8, 7});
  EXPECT_EQ(im.pixels()[(1 * 3 + 2) * 3], 9);
  EXPECT_EQ(im.at(2, 1), (Rgb{9, 8, 7}));
  im.set(-1, 0, kBlack);  // ignored, not a crash
  im.set(3, 0, kBlack);
  EXPECT_EQ(count(im, kBlack), 0);
  EXPECT_THROW(im.at(3, 0), std::out_of_range);
}

TEST(Image, RefusesEmptyOrHugeSides) {
  EXPECT_THROW(Image(0, 5), std::invalid_argument);
  EXPECT_THROW(Image(5, -1), std::invalid_argument);
  EXPECT_THROW(Image(kMaxImageSide + 1, 5), std::invalid_argument);
}

TEST(Image, FillRectIsClippedAndInclusive) {
  Image im(10, 10);
  im.fill_rect(8, 8, 20, 20, kBlack);
  EXPECT_EQ(count(im, kBlack), 4);
  im.fill_rect(3, 2, 1, 1, kGrey);  // corners in any order
  EXPECT_EQ(count(im, kGrey), 6);
}

TEST(ColourMap, EndsAreTheAnchorsAndNanIsGrey) {
  EXPECT_EQ(colour_at(ColourMap::kViridis, 0.0), (Rgb{68, 1, 84}));
  EXPECT_EQ(colour_at(ColourMap::kViridis, 1.0), (Rgb{253, 231, 37}));
  EXPECT_EQ(colour_at(ColourMap::kViridis, 7.0), colour_at(ColourMap::kViridis, 1.0));
  EXPECT_EQ(colour_at(ColourMap::kError, -1.0), colour_at(ColourMap::kError, 0.0));
  EXPECT_EQ(colour_at(ColourMap::kError, std::nan("")), kGrey);
  // Low errors are blue, high ones red.
  EXPECT_GT(colour_at(ColourMap::kError, 0.0).b, 150);
  EXPECT_GT(colour_at(ColourMap::kError, 1.0).r, 150);
  EXPECT_DOUBLE_EQ(normalise(0.05, 0.0, 0.2), 0.25);
  EXPECT_DOUBLE_EQ(normalise(5, 0.0, 0.2), 1.0);
  EXPECT_DOUBLE_EQ(normalise(5, 1.0, 1.0), 0.0);
}

TEST(Raster, LinesCoverBothEndsAndOnePixelPerStep) {
  Image im(20, 20);
  draw_line(im, 2, 3, 12, 8, kBlack);
  EXPECT_EQ(im.at(2, 3), kBlack);
  EXPECT_EQ(im.at(12, 8), kBlack);
  EXPECT_EQ(count(im, kBlack), 11);  // the longer axis spans 11 pixels
  Image thick(20, 20);
  draw_line(thick, 5, 10, 15, 10, kBlack, 3);
  EXPECT_EQ(count(thick, kBlack), 13 * 3);  // the square brush reaches one pixel past each end
}

TEST(Raster, TextHasAWidthAndRefusesUnknownCharacters) {
  EXPECT_EQ(text_width("0.20 m", 2), 6 * 8 - 2);
  EXPECT_EQ(text_width("", 2), 0);
  Image im(60, 20);
  draw_text(im, 1, 1, "1", kBlack, 1);
  EXPECT_EQ(count(im, kBlack), 2 + 1 + 1 + 1 + 3);  // rows of '1': .#. ##. .#. .#. ###
  EXPECT_EQ(im.at(2, 1), kBlack);
  EXPECT_THROW(draw_text(im, 0, 0, "ok?", kBlack), std::invalid_argument);
  EXPECT_NO_THROW(draw_text(im, 0, 0, "RMS 0.012 m", kBlack));
}

}  // namespace
}  // namespace armap::render
