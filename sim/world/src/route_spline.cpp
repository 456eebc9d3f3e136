#include "route_spline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace armap::sim {

RouteSpline::RouteSpline(const std::vector<Eigen::Vector2d>& polygon, bool closed, double spacing_m) : closed_(closed) {
  if (polygon.size() < 2) throw std::invalid_argument("a route needs at least 2 waypoints");
  // A spline cannot turn on the spot: a route doubling back would make a cusp (infinite yaw
  // rate), so sharp reversals are an authoring error.
  const std::size_t n_poly = polygon.size();
  for (std::size_t i = 0; i < n_poly; ++i) {
    if (!closed && (i == 0 || i + 1 == n_poly)) continue;
    const Eigen::Vector2d in = polygon[i] - polygon[(i + n_poly - 1) % n_poly];
    const Eigen::Vector2d out = polygon[(i + 1) % n_poly] - polygon[i];
    if (in.norm() > 1e-6 && out.norm() > 1e-6 && in.normalized().dot(out.normalized()) < -0.8)
      throw std::invalid_argument("route turns back on itself (more than ~145 deg) at waypoint " + std::to_string(i));
  }
  std::vector<Eigen::Vector2d> pts;
  std::vector<long> vertex_knot;  // control index (= knot) of each polygon vertex
  const std::size_t n_edges = closed ? polygon.size() : polygon.size() - 1;
  for (std::size_t e = 0; e < n_edges; ++e) {
    const Eigen::Vector2d a = polygon[e], b = polygon[(e + 1) % polygon.size()];
    const double len = (b - a).norm();
    if (len < 1e-6) throw std::invalid_argument("route has two equal consecutive waypoints");
    vertex_knot.push_back(static_cast<long>(pts.size()));
    const int m = std::max(1, static_cast<int>(std::ceil(len / spacing_m - 1e-9)));
    for (int k = 0; k < m; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / m));
  }
  if (!closed) {
    vertex_knot.push_back(static_cast<long>(pts.size()));
    pts.push_back(polygon.back());
  }
  control_ = std::move(pts);
  // Closed: knot i of the periodic spline sits near control i, segment i runs from knot i to
  // i+1. Open: phantom controls 2 P0 - P1 and 2 Pn - Pn-1 make the curve start and end exactly
  // at the route's ends with a non-zero tangent.
  segments_ = closed_ ? static_cast<int>(control_.size()) : static_cast<int>(control_.size()) - 1;
  table_s_.assign(static_cast<std::size_t>(segments_) * kSubsteps + 1, 0.0);
  for (int k = 0; k < segments_ * kSubsteps; ++k) {
    const double u0 = static_cast<double>(k) / kSubsteps, u1 = static_cast<double>(k + 1) / kSubsteps;
    table_s_[static_cast<std::size_t>(k) + 1] = table_s_[static_cast<std::size_t>(k)] + arc_between(u0, u1);
  }
  length_m_ = table_s_.back();
  for (const long knot : vertex_knot) vertex_arc_m_.push_back(table_s_[static_cast<std::size_t>(knot) * kSubsteps]);
  if (closed_) vertex_arc_m_.resize(polygon.size());
}

Eigen::Vector2d RouteSpline::control(long i) const {
  const long n = static_cast<long>(control_.size());
  if (closed_) return control_[static_cast<std::size_t>(((i % n) + n) % n)];
  if (i < 0) return 2.0 * control_.front() - control_[1];
  if (i >= n) return 2.0 * control_.back() - control_[static_cast<std::size_t>(n - 2)];
  return control_[static_cast<std::size_t>(i)];
}

// Segment j (u in [j, j+1]) uses controls j-1 .. j+2.
Eigen::Vector2d RouteSpline::position_u(double u) const {
  const long j = std::clamp(static_cast<long>(std::floor(u)), 0L, static_cast<long>(segments_) - 1);
  const double t = u - static_cast<double>(j), t2 = t * t, t3 = t2 * t;
  const double b0 = (1 - t) * (1 - t) * (1 - t) / 6.0, b1 = (3 * t3 - 6 * t2 + 4) / 6.0;
  const double b2 = (-3 * t3 + 3 * t2 + 3 * t + 1) / 6.0, b3 = t3 / 6.0;
  return b0 * control(j - 1) + b1 * control(j) + b2 * control(j + 1) + b3 * control(j + 2);
}

Eigen::Vector2d RouteSpline::derivative_u(double u) const {
  const long j = std::clamp(static_cast<long>(std::floor(u)), 0L, static_cast<long>(segments_) - 1);
  const double t = u - static_cast<double>(j), t2 = t * t;
  const double d0 = -(1 - t) * (1 - t) / 2.0, d1 = (3 * t2 - 4 * t) / 2.0;
  const double d2 = (-3 * t2 + 2 * t + 1) / 2.0, d3 = t2 / 2.0;
  return d0 * control(j - 1) + d1 * control(j) + d2 * control(j + 1) + d3 * control(j + 2);
}

Eigen::Vector2d RouteSpline::second_derivative_u(double u) const {
  const long j = std::clamp(static_cast<long>(std::floor(u)), 0L, static_cast<long>(segments_) - 1);
  const double t = u - static_cast<double>(j);
  return (1 - t) * control(j - 1) + (3 * t - 2) * control(j) + (1 - 3 * t) * control(j + 1) + t * control(j + 2);
}

double RouteSpline::wrap(double s_m) const {
  if (closed_) {
    s_m = std::fmod(s_m, length_m_);
    return s_m < 0.0 ? s_m + length_m_ : s_m;
  }
  return std::clamp(s_m, 0.0, length_m_);
}

double RouteSpline::curvature(double s_m) const {
  const double u = u_of_s(wrap(s_m));
  const Eigen::Vector2d d1 = derivative_u(u), d2 = second_derivative_u(u);
  const double speed = d1.norm();
  return speed > 0.0 ? std::abs(d1.x() * d2.y() - d1.y() * d2.x()) / (speed * speed * speed) : 0.0;
}

double RouteSpline::arc_between(double u0, double u1) const {
  // 5-point Gauss-Legendre; |B'| is smooth on a sub-step, so this is exact to ~1e-12 m.
  static constexpr double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                  0.9061798459386640};
  static constexpr double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                  0.2369268850561891};
  const double half = 0.5 * (u1 - u0), mid = 0.5 * (u0 + u1);
  double sum = 0.0;
  for (int i = 0; i < 5; ++i) sum += w[i] * derivative_u(mid + half * x[i]).norm();
  return half * sum;
}

double RouteSpline::u_of_s(double s_m) const {
  // Table lookup, then Newton on s(u) = s_m (converges to rounding in 2-3 steps, so u(s) is a
  // smooth function and the poses have no kinks at table entries).
  const auto it = std::upper_bound(table_s_.begin(), table_s_.end(), s_m);
  const std::size_t k =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - table_s_.begin()), 1, table_s_.size() - 1) - 1;
  const double u_k = static_cast<double>(k) / kSubsteps;
  const double ds = table_s_[k + 1] - table_s_[k];
  double u = u_k + (ds > 0.0 ? (s_m - table_s_[k]) / ds : 0.0) / kSubsteps;
  for (int iter = 0; iter < 4; ++iter) {
    const double f = table_s_[k] + arc_between(u_k, u) - s_m;
    const double speed = derivative_u(u).norm();
    if (speed <= 0.0) break;
    const double step = f / speed;
    u -= step;
    if (std::abs(step) < 1e-15) break;
  }
  return u;
}

void RouteSpline::evaluate(double s_m, Eigen::Vector2d& point, Eigen::Vector2d& tangent) const {
  const double u = u_of_s(wrap(s_m));
  point = position_u(u);
  tangent = derivative_u(u).normalized();
}

}  // namespace armap::sim
