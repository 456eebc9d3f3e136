#include "armap/io/point_cloud.hpp"

#include <cmath>

namespace armap::io {

namespace {
void check(std::string& out, std::size_t n, std::size_t points, const char* what) {
  if (out.empty() && n != 0 && n != points) {
    out = std::to_string(n) + " " + what + " for " + std::to_string(points) + " points";
  }
}
}  // namespace

std::string point_cloud_problem(const PointCloud& c) {
  std::string why;
  check(why, c.normals.size(), c.points.size(), "normals");
  check(why, c.intensity.size(), c.points.size(), "intensity values");
  check(why, c.ring.size(), c.points.size(), "ring values");
  check(why, c.observations.size(), c.points.size(), "observation counts");
  check(why, c.time_s.size(), c.points.size(), "time values");
  if (!why.empty()) return why;
  for (std::size_t i = 0; i < c.time_s.size(); ++i) {
    if (std::abs(c.time_s[i]) > kMaxRelativeTimeS) {
      return "time " + std::to_string(c.time_s[i]) + " s of point " + std::to_string(i) +
             " is not relative (t is float32 seconds from stamp_tst_us; |t| <= 1e5 s)";
    }
  }
  return why;
}

}  // namespace armap::io
