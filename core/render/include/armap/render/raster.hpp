// Lines and labels on an Image: the strokes every picture is made of.
#pragma once

#include <string_view>

#include "armap/render/image.hpp"

namespace armap::render {

// A line from (x0, y0) to (x1, y1) in pixels (Bresenham), `width` pixels thick (a square brush),
// clipped to the image.
void draw_line(Image& image, int x0, int y0, int x1, int y1, Rgb c, int width = 1);

// Text in the built-in 3x5 pixel font, each font pixel drawn as scale x scale pixels, top-left
// corner at (x, y). It has the characters labels need: digits, ". - + % : / ( ) = <" , space and
// the letters a-z (upper case is drawn as lower case). std::invalid_argument for any other
// character, so a label never silently loses a glyph.
void draw_text(Image& image, int x, int y, std::string_view text, Rgb c, int scale = 2);

// Width in pixels of draw_text's output; the height is 5 * scale.
int text_width(std::string_view text, int scale = 2);

}  // namespace armap::render
