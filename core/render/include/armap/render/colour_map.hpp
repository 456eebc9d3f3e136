// Colour maps for values on a picture: t in [0, 1] to a colour, piecewise linear between a few
// anchors (no lookup table to vendor).
#pragma once

#include "armap/render/image.hpp"

namespace armap::render {

enum class ColourMap {
  kViridis,  // dark blue-violet -> teal -> yellow; perceptually ordered, for heights
  kError,    // blue (good) -> green -> yellow -> red (bad); for errors on a white background
};

// t is clamped to [0, 1]; NaN maps to grey.
Rgb colour_at(ColourMap map, double t);

// t of v in [lo, hi] (0 below, 1 above; lo == hi gives 0).
double normalise(double v, double lo, double hi);

}  // namespace armap::render
