// Synthetic lidar rings with known geometry for the feature tests: one horizontal ring (z = 0)
// from a lidar at the origin, cast against 2D line segments (walls) and circles (poles), with
// the RS-16's 0.2 deg azimuth step at 600 rpm.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "armap/types/scan.hpp"

namespace armap::features::test {

inline constexpr double kDeg = std::numbers::pi / 180.0;
inline constexpr double kStepRad = 0.2 * kDeg;
inline constexpr std::int32_t kStepNs = 55'500;  // 0.2 deg at 600 rpm

struct Segment {
  double ax, ay, bx, by;
};
struct Circle {
  double cx, cy, r;
};
struct World2d {
  std::vector<Segment> walls;
  std::vector<Circle> poles;

  // Range along the ray at azimuth az (rad), or none.
  std::optional<double> cast(double az) const {
    const double dx = std::cos(az), dy = std::sin(az);
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& s : walls) {
      const double ex = s.bx - s.ax, ey = s.by - s.ay;
      const double den = dx * ey - dy * ex;
      if (std::fabs(den) < 1e-12) continue;
      const double t = (s.ax * ey - s.ay * ex) / den;  // along the ray
      const double u = (s.ax * dy - s.ay * dx) / den;  // along the segment
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    for (const Circle& c : poles) {
      const double b = dx * c.cx + dy * c.cy;
      const double disc = b * b - (c.cx * c.cx + c.cy * c.cy - c.r * c.r);
      if (disc < 0) continue;
      const double t = b - std::sqrt(disc);
      if (t > 0) best = std::min(best, t);
    }
    if (!std::isfinite(best)) return std::nullopt;
    return best;
  }
};

// One ring over [from_deg, to_deg): one firing per 0.2 deg, a point for every ray that hits,
// dt_ns from the firing index (so a missing return leaves a gap in time and azimuth). `skip`
// drops returns by firing index (no-return shots). noise_m adds Gaussian range noise.
inline void add_ring(const World2d& world, double from_deg, double to_deg, std::vector<LidarPoint>& out,
                     std::uint16_t ring = 0, double noise_m = 0.0, std::uint32_t seed = 1,
                     const std::vector<int>& skip = {}) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m > 0 ? noise_m : 1.0);
  const int n = static_cast<int>(std::lround((to_deg - from_deg) / 0.2));
  for (int i = 0; i < n; ++i) {
    const double az = (from_deg + 0.2 * i) * kDeg;
    const std::optional<double> r = world.cast(az);
    const double e = noise_m > 0 ? noise(rng) : 0.0;
    bool skipped = false;
    for (int s : skip) skipped = skipped || s == i;
    if (!r || skipped) continue;
    const double range = *r + e;
    LidarPoint p;
    p.x = static_cast<float>(range * std::cos(az));
    p.y = static_cast<float>(range * std::sin(az));
    p.z = 0.0f;
    p.ring = ring;
    p.dt_ns = i * kStepNs;
    p.intensity = 50.0f;
    out.push_back(p);
  }
}

inline double dist2d(const LidarPoint& p, double x, double y) {
  return std::hypot(static_cast<double>(p.x) - x, static_cast<double>(p.y) - y);
}

}  // namespace armap::features::test
