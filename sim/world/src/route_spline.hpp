// The operator's path: a uniform cubic B-spline (C2) on the route polygon densified to ~1 m
// control spacing, so it follows corridors closely (a 90 deg corner is cut by ~0.24 m) while
// the curvature, and so the turning rate a gyro sees, stays continuous. Arc-length parametrised.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "armap/sim/world/scene.hpp"

namespace armap::sim {

class RouteSpline {
 public:
  RouteSpline() = default;
  // closed: periodic spline through the polygon and back to its start.
  RouteSpline(const std::vector<Eigen::Vector2d>& polygon, bool closed, double control_spacing_m = 1.0);

  double length_m() const { return length_m_; }
  bool closed() const { return closed_; }
  // Arc length at which the curve is nearest polygon vertex i (where the route's stops are).
  double vertex_arc_m(std::size_t i) const { return vertex_arc_m_[i]; }

  // Point and unit tangent at arc length s (wrapped for a closed path, clamped otherwise).
  void evaluate(double s_m, Eigen::Vector2d& point, Eigen::Vector2d& tangent) const;
  // Unsigned curvature (1/m) at arc length s.
  double curvature(double s_m) const;
  Eigen::Vector2d point(double s_m) const {
    Eigen::Vector2d p, t;
    evaluate(s_m, p, t);
    return p;
  }

 private:
  static constexpr int kSubsteps = 16;  // arc-length table entries per spline segment
  Eigen::Vector2d control(long i) const;
  Eigen::Vector2d position_u(double u) const;
  Eigen::Vector2d derivative_u(double u) const;
  Eigen::Vector2d second_derivative_u(double u) const;
  double wrap(double s_m) const;
  double arc_between(double u0, double u1) const;  // Gauss-Legendre
  double u_of_s(double s_m) const;

  std::vector<Eigen::Vector2d> control_;
  bool closed_ = false;
  int segments_ = 0;
  std::vector<double> table_s_;  // arc length at u = k / kSubsteps
  std::vector<double> vertex_arc_m_;
  double length_m_ = 0.0;
};

}  // namespace armap::sim
