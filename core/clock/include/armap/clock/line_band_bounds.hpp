// The range of values at x = 0 of every line v(x) = c + slope * x that passes below a set of
// "upper" points and above a set of "lower" points, with |slope| <= max_slope.
//
// This is the whole of what the IMU's (pulse TST, SampleTimeFine) pairs say about its sample
// times (imu_sample_clock.hpp): each answer puts its sample at or before the pulse (an upper
// point) and the next internal sample after it (a lower point). A 2-variable linear program:
// hi(slope) = min over upper points is concave, lo(slope) = max over lower points is convex, so
// their gap is concave and the feasible slopes form one interval, found by golden-section search
// and bisection in O(points) per step.
#pragma once

#include <cstddef>
#include <optional>
#include <span>

namespace armap::clock {

struct BandPoint {
  double x = 0;
  double y = 0;
};

struct LineBandRange {
  double lo = 0;                      // least value at x = 0 of a feasible line
  double hi = 0;                      // greatest value at x = 0 of a feasible line
  double slope_lo = 0, slope_hi = 0;  // the feasible slopes
};

// nullopt when no line fits (the points contradict a straight line within max_slope).
// `slack` widens every constraint (both sides) to absorb rounding of the inputs.
std::optional<LineBandRange> line_band_range(std::span<const BandPoint> upper, std::span<const BandPoint> lower,
                                             double max_slope, double slack);

}  // namespace armap::clock
