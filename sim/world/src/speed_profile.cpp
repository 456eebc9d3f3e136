#include "speed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "armap/sim/common/random.hpp"

namespace armap::sim {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double smoothstep5(double x) { return x * x * x * (10.0 + x * (-15.0 + 6.0 * x)); }
// Integral of smoothstep5 from 0 to x (1/2 at x = 1).
double smoothstep5_integral(double x) { return x * x * x * x * (2.5 + x * (-3.0 + x)); }

// Zero-mean wobble on [0, 1]: sin(2 pi n x) sin^2(pi x); it and its first two derivatives vanish
// at both ends, so it joins the constant cruise speed smoothly, and its integral is zero, so
// the leg's length is kept.
double wobble(double x, int n) {
  const double s = std::sin(0.5 * kTwoPi * x);
  return std::sin(kTwoPi * n * x) * s * s;
}
// Integral of wobble from 0 to x: sin(a)(1 - cos(b))/2 = sin(a)/2 - (sin(a+b) + sin(a-b))/4.
double wobble_integral(double x, int n) {
  auto int_sin = [x](double k) { return k == 0.0 ? 0.0 : (1.0 - std::cos(kTwoPi * k * x)) / (kTwoPi * k); };
  return 0.5 * int_sin(n) - 0.25 * (int_sin(n + 1.0) + int_sin(n - 1.0));
}

}  // namespace

SpeedProfile::SpeedProfile(const std::vector<RestPoint>& rests, double cruise_m_s, double ramp_s, std::uint64_t seed) {
  Random rng(seed, "operator_speed");
  double t = rests.empty() ? 0.0 : rests.front().rest_s;
  for (std::size_t i = 0; i + 1 < rests.size(); ++i) {
    Leg leg;
    leg.t_start_s = t;
    leg.s_start_m = rests[i].s_m;
    leg.length_m = rests[i + 1].s_m - rests[i].s_m;
    // +-3 % per leg and up to +-2 % within it: the +-5 % a person's pace varies by.
    leg.cruise_m_s = cruise_m_s * (1.0 + rng.uniform(-0.03, 0.03));
    leg.ramp_s = ramp_s;
    // Each ramp covers cruise * ramp / 2; a leg too short for both walks slower.
    if (leg.length_m < leg.cruise_m_s * ramp_s) leg.cruise_m_s = leg.length_m / ramp_s;
    leg.duration_s = leg.length_m / leg.cruise_m_s + ramp_s;
    const double cruise_window_s = leg.duration_s - 2.0 * ramp_s;
    leg.wobble_cycles = std::max(1, static_cast<int>(std::lround(cruise_window_s / 7.0)));
    leg.wobble = cruise_window_s > 1.0 ? rng.uniform(0.01, 0.02) : 0.0;
    legs_.push_back(leg);
    t += leg.duration_s + rests[i + 1].rest_s;
  }
}

void SpeedProfile::evaluate(double t_s, double& s_m, double& v_m_s) const {
  v_m_s = 0.0;
  if (legs_.empty() || t_s <= legs_.front().t_start_s) {
    s_m = legs_.empty() ? 0.0 : legs_.front().s_start_m;
    return;
  }
  // Last leg starting at or before t.
  const auto it =
      std::upper_bound(legs_.begin(), legs_.end(), t_s, [](double t, const Leg& l) { return t < l.t_start_s; });
  const Leg& leg = *(it - 1);
  const double tau = t_s - leg.t_start_s;
  if (tau >= leg.duration_s) {
    s_m = leg.s_start_m + leg.length_m;  // standing at the rest after this leg
    return;
  }
  const double v = leg.cruise_m_s, tr = leg.ramp_s, T = leg.duration_s;
  if (tau < tr) {
    s_m = leg.s_start_m + v * tr * smoothstep5_integral(tau / tr);
    v_m_s = v * smoothstep5(tau / tr);
  } else if (tau > T - tr) {
    const double x = (T - tau) / tr;
    s_m = leg.s_start_m + leg.length_m - v * tr * smoothstep5_integral(x);
    v_m_s = v * smoothstep5(x);
  } else {
    const double window = T - 2.0 * tr;
    const double x = window > 0.0 ? (tau - tr) / window : 0.0;
    s_m = leg.s_start_m + v * (0.5 * tr + (tau - tr)) + v * leg.wobble * window * wobble_integral(x, leg.wobble_cycles);
    v_m_s = v * (1.0 + leg.wobble * wobble(x, leg.wobble_cycles));
  }
}

}  // namespace armap::sim
