#include "mti3_clock.hpp"

#include <cmath>
#include <numbers>

namespace armap::sim::detail {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}

ImuClock::ImuClock(double tau0_s, double drift_ppm, double wander_ppm, double wander_period_s, double wander_phase_rad)
    : tau0_s_(tau0_s),
      drift_(drift_ppm * 1e-6),
      wander_(wander_ppm * 1e-6),
      period_s_(wander_period_s),
      phase_(wander_phase_rad) {}

double ImuClock::rate(double t_s) const { return 1.0 + drift_ + wander_ * std::sin(kTwoPi * t_s / period_s_ + phase_); }

double ImuClock::tau(double t_s) const {
  const double w = wander_ * period_s_ / kTwoPi * (std::cos(phase_) - std::cos(kTwoPi * t_s / period_s_ + phase_));
  return tau0_s_ + t_s * (1.0 + drift_) + w;
}

double ImuClock::t_of_tau(double tau_s) const {
  double t = (tau_s - tau0_s_) / (1.0 + drift_);
  for (int i = 0; i < 4; ++i) t -= (tau(t) - tau_s) / rate(t);
  return t;
}

}  // namespace armap::sim::detail
