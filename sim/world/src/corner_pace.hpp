// People slow down in tight turns. The walk is timed on a "pace distance" sigma(s) = int w ds,
// where w(s) >= 1 grows with the path's curvature, so the speed along the path, ds/dt =
// (dsigma/dt) / w(s), drops where the curve is tight (lateral acceleration ~1 m/s^2 instead of
// the ~4 m/s^2 a 1.2 m/s walk round a spline corner would need). w is a smoothed, uniform
// cubic B-spline in s, so s(t) stays C2 and the turning rate the gyro sees stays continuous.
#pragma once

#include <vector>

#include "route_spline.hpp"

namespace armap::sim {

class CornerPace {
 public:
  CornerPace() = default;
  CornerPace(const RouteSpline& path, double cruise_m_s, double lateral_accel_m_s2);

  double lap_sigma() const { return sigma_.back(); }
  double weight(double s_m) const;  // w(s), s within [0, lap length]
  double sigma_of_s(double s_m) const;
  double s_of_sigma(double sigma) const;

 private:
  double coefficient(long k) const;
  static constexpr double kStepM = 0.1;
  bool closed_ = false;
  double length_m_ = 0.0;
  int segments_ = 0;
  std::vector<double> coeff_;  // B-spline coefficients, one per grid point
  std::vector<double> sigma_;  // sigma at each grid point
};

}  // namespace armap::sim
