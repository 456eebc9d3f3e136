#include "armap/clock/line_band_bounds.hpp"

#include <algorithm>
#include <limits>

namespace armap::clock {
namespace {

// Slopes are ~1e-4 wide; 60 golden steps shrink the interval by 0.618^60 ~ 3e-13 of it, far below
// the sub-microsecond effect a slope error has over a window of minutes (1e-13 * 1e9 us).
constexpr int kGoldenSteps = 60;
constexpr int kBisectSteps = 50;
constexpr double kGolden = 0.6180339887498949;

struct Envelopes {
  std::span<const BandPoint> upper, lower;
  double slack;
  // Lowest upper constraint at x = 0 for this slope: c <= y - slope * x for every upper point.
  double hi(double slope) const {
    double v = std::numeric_limits<double>::infinity();
    for (const BandPoint& p : upper) v = std::min(v, p.y - slope * p.x);
    return v + slack;
  }
  double lo(double slope) const {
    double v = -std::numeric_limits<double>::infinity();
    for (const BandPoint& p : lower) v = std::max(v, p.y - slope * p.x);
    return v - slack;
  }
  double gap(double slope) const { return hi(slope) - lo(slope); }
};

// Maximiser of a concave f on [a, b].
template <typename F>
double argmax_concave(F f, double a, double b) {
  double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < kGoldenSteps; ++i) {
    if (f1 < f2) {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kGolden * (b - a);
      f2 = f(x2);
    } else {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kGolden * (b - a);
      f1 = f(x1);
    }
  }
  return 0.5 * (a + b);
}

// The end of the feasible interval between `inside` (gap >= 0) and `outside` (gap < 0).
double feasible_edge(const Envelopes& e, double inside, double outside) {
  for (int i = 0; i < kBisectSteps; ++i) {
    const double mid = 0.5 * (inside + outside);
    (e.gap(mid) >= 0 ? inside : outside) = mid;
  }
  return inside;
}

}  // namespace

std::optional<LineBandRange> line_band_range(std::span<const BandPoint> upper, std::span<const BandPoint> lower,
                                             double max_slope, double slack) {
  if (upper.empty() || lower.empty() || !(max_slope >= 0)) return std::nullopt;
  const Envelopes e{upper, lower, slack};
  const double best = argmax_concave([&](double s) { return e.gap(s); }, -max_slope, max_slope);
  if (!(e.gap(best) >= 0)) return std::nullopt;
  LineBandRange r;
  r.slope_lo = e.gap(-max_slope) >= 0 ? -max_slope : feasible_edge(e, best, -max_slope);
  r.slope_hi = e.gap(max_slope) >= 0 ? max_slope : feasible_edge(e, best, max_slope);
  r.hi = e.hi(argmax_concave([&](double s) { return e.hi(s); }, r.slope_lo, r.slope_hi));
  r.lo = e.lo(argmax_concave([&](double s) { return -e.lo(s); }, r.slope_lo, r.slope_hi));
  if (r.lo > r.hi) r.lo = r.hi = 0.5 * (r.lo + r.hi);
  return r;
}

}  // namespace armap::clock
