#include "corner_pace.hpp"

#include <algorithm>
#include <cmath>

namespace armap::sim {

CornerPace::CornerPace(const RouteSpline& path, double cruise_m_s, double lateral_accel_m_s2)
    : closed_(path.closed()), length_m_(path.length_m()) {
  segments_ = std::max(1, static_cast<int>(std::ceil(length_m_ / kStepM)));
  const double h = length_m_ / segments_;
  const int n = closed_ ? segments_ : segments_ + 1;
  // w = (1 + (v^2 kappa / a)^2)^(1/4): 1 on straights, cruise / sqrt(a / kappa) in tight turns.
  std::vector<double> raw(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double q = cruise_m_s * cruise_m_s * path.curvature(k * h) / lateral_accel_m_s2;
    raw[static_cast<std::size_t>(k)] = std::pow(1.0 + q * q, 0.25);
  }
  // Gaussian smoothing (sigma 0.4 m): the slowing starts a step or two before the turn.
  const double sigma_m = 0.4;
  const int reach = static_cast<int>(std::ceil(3.0 * sigma_m / h));
  coeff_.assign(static_cast<std::size_t>(n), 1.0);
  for (int k = 0; k < n; ++k) {
    double sum = 0.0, wsum = 0.0;
    for (int j = -reach; j <= reach; ++j) {
      int idx = k + j;
      if (closed_)
        idx = ((idx % n) + n) % n;
      else if (idx < 0 || idx >= n)
        continue;
      const double g = std::exp(-0.5 * std::pow(j * h / sigma_m, 2));
      sum += g * raw[static_cast<std::size_t>(idx)];
      wsum += g;
    }
    coeff_[static_cast<std::size_t>(k)] = sum / wsum;
  }
  // Exact segment integrals of the B-spline: the basis functions integrate to 1/24, 11/24,
  // 11/24, 1/24 over a unit segment.
  sigma_.assign(static_cast<std::size_t>(segments_) + 1, 0.0);
  for (int k = 0; k < segments_; ++k)
    sigma_[static_cast<std::size_t>(k) + 1] =
        sigma_[static_cast<std::size_t>(k)] +
        h * (coefficient(k - 1) + 11.0 * coefficient(k) + 11.0 * coefficient(k + 1) + coefficient(k + 2)) / 24.0;
}

double CornerPace::coefficient(long k) const {
  const long n = static_cast<long>(coeff_.size());
  if (closed_) return coeff_[static_cast<std::size_t>(((k % n) + n) % n)];
  return coeff_[static_cast<std::size_t>(std::clamp(k, 0L, n - 1))];
}

double CornerPace::weight(double s_m) const {
  const double h = length_m_ / segments_;
  const double x = std::clamp(s_m, 0.0, length_m_) / h;
  const long j = std::clamp(static_cast<long>(std::floor(x)), 0L, static_cast<long>(segments_) - 1);
  const double t = x - static_cast<double>(j), t2 = t * t, t3 = t2 * t;
  return ((1 - t) * (1 - t) * (1 - t) * coefficient(j - 1) + (3 * t3 - 6 * t2 + 4) * coefficient(j) +
          (-3 * t3 + 3 * t2 + 3 * t + 1) * coefficient(j + 1) + t3 * coefficient(j + 2)) /
         6.0;
}

double CornerPace::sigma_of_s(double s_m) const {
  const double h = length_m_ / segments_;
  const double x = std::clamp(s_m, 0.0, length_m_) / h;
  const long j = std::clamp(static_cast<long>(std::floor(x)), 0L, static_cast<long>(segments_) - 1);
  const double t = x - static_cast<double>(j), t2 = t * t, t3 = t2 * t, t4 = t3 * t;
  // Integrals from 0 to t of the four basis functions.
  const double i0 = (1.0 - std::pow(1.0 - t, 4)) / 24.0;
  const double i1 = (0.75 * t4 - 2.0 * t3 + 4.0 * t) / 6.0;
  const double i2 = (-0.75 * t4 + t3 + 1.5 * t2 + t) / 6.0;
  const double i3 = t4 / 24.0;
  return sigma_[static_cast<std::size_t>(j)] +
         h * (i0 * coefficient(j - 1) + i1 * coefficient(j) + i2 * coefficient(j + 1) + i3 * coefficient(j + 2));
}

double CornerPace::s_of_sigma(double sigma) const {
  sigma = std::clamp(sigma, 0.0, lap_sigma());
  const double h = length_m_ / segments_;
  const auto it = std::upper_bound(sigma_.begin(), sigma_.end(), sigma);
  const std::size_t k =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - sigma_.begin()), 1, sigma_.size() - 1) - 1;
  const double span = sigma_[k + 1] - sigma_[k];
  double s = (static_cast<double>(k) + (span > 0.0 ? (sigma - sigma_[k]) / span : 0.0)) * h;
  // Newton; w >= 1 and smooth, so 3-4 steps reach rounding.
  for (int iter = 0; iter < 5; ++iter) {
    const double step = (sigma_of_s(s) - sigma) / weight(s);
    s -= step;
    if (std::abs(step) < 1e-13) break;
  }
  return std::clamp(s, 0.0, length_m_);
}

}  // namespace armap::sim
