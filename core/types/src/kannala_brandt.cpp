#include "armap/types/kannala_brandt.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace armap {
namespace {

double kb_slope(const KannalaBrandt& m, double t) {
  const double t2 = t * t;
  return 1.0 + t2 * (3.0 * m.k1 + t2 * (5.0 * m.k2 + t2 * (7.0 * m.k3 + t2 * 9.0 * m.k4)));
}

}  // namespace

double kb_distort(const KannalaBrandt& m, double theta) {
  const double t2 = theta * theta;
  return theta * (1.0 + t2 * (m.k1 + t2 * (m.k2 + t2 * (m.k3 + t2 * m.k4))));
}

double kb_max_theta(const KannalaBrandt& m) {
  // The slope is a polynomial in theta^2: the first sign change, stepped at 0.001 rad (0.06 deg)
  // and refined by bisection.
  constexpr double kStep = 1e-3;
  double lo = 0.0;
  for (double t = kStep; t <= std::numbers::pi; t += kStep) {
    if (kb_slope(m, t) <= 0.0) {
      double hi = t;
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        (kb_slope(m, mid) > 0.0 ? lo : hi) = mid;
      }
      return lo;
    }
    lo = t;
  }
  return std::numbers::pi;
}

std::optional<Eigen::Vector2d> FisheyeModel::project(const Eigen::Vector3d& p) const {
  const KannalaBrandt& m = m_;
  if (!p.allFinite()) return std::nullopt;
  const double r = std::hypot(p.x(), p.y());
  if (r == 0.0 && p.z() <= 0.0) return std::nullopt;  // the centre, or straight behind
  const double theta = std::atan2(r, p.z());
  if (theta > max_theta_) return std::nullopt;
  if (r == 0.0) return Eigen::Vector2d(m.cx, m.cy);
  const double scale = kb_distort(m, theta) / r;
  return Eigen::Vector2d(m.fx * scale * p.x() + m.cx, m.fy * scale * p.y() + m.cy);
}

std::optional<Eigen::Vector3d> FisheyeModel::unproject(const Eigen::Vector2d& pixel) const {
  const KannalaBrandt& m = m_;
  if (!(m.fx != 0.0 && m.fy != 0.0) || !pixel.allFinite()) return std::nullopt;
  const double x = (pixel.x() - m.cx) / m.fx, y = (pixel.y() - m.cy) / m.fy;
  const double theta_d = std::hypot(x, y);
  if (theta_d == 0.0) return Eigen::Vector3d(0.0, 0.0, 1.0);
  const double max_theta = max_theta_;
  if (theta_d > max_theta_d_) return std::nullopt;
  // Newton on theta_d(theta) = theta_d from theta = theta_d: the polynomial is monotonic below
  // max_theta, so a few steps reach double precision; kept inside [0, max_theta].
  double theta = std::min(theta_d, max_theta);
  for (int i = 0; i < 20; ++i) {
    const double step = (kb_distort(m, theta) - theta_d) / kb_slope(m, theta);
    theta = std::clamp(theta - step, 0.0, max_theta);
    if (std::abs(step) < 1e-12) break;
  }
  const double s = std::sin(theta) / theta_d;
  return Eigen::Vector3d(s * x, s * y, std::cos(theta));
}

}  // namespace armap
