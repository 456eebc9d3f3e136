#include "armap/render/colour_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace armap::render {
namespace {

// Anchors at t = 0, 0.25, 0.5, 0.75, 1. Viridis: matplotlib's values at those points.
constexpr std::array<Rgb, 5> kViridisAnchors = {{{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98},
                                                {253, 231, 37}}};
constexpr std::array<Rgb, 5> kErrorAnchors = {{{20, 40, 190}, {0, 160, 230}, {30, 180, 60}, {245, 200, 0},
                                              {210, 20, 20}}};

std::uint8_t mix(std::uint8_t a, std::uint8_t b, double f) {
  return static_cast<std::uint8_t>(std::lround(a + (b - a) * f));
}

}  // namespace

Rgb colour_at(ColourMap map, double t) {
  if (std::isnan(t)) return kGrey;
  const std::array<Rgb, 5>& anchors = map == ColourMap::kViridis ? kViridisAnchors : kErrorAnchors;
  const double s = std::clamp(t, 0.0, 1.0) * (anchors.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(s), anchors.size() - 2);
  const double f = s - static_cast<double>(i);
  const Rgb& a = anchors[i];
  const Rgb& b = anchors[i + 1];
  return {mix(a.r, b.r, f), mix(a.g, b.g, f), mix(a.b, b.b, f)};
}

double normalise(double v, double lo, double hi) {
  if (!(hi > lo)) return 0.0;
  return std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
}

}  // namespace armap::render
