// The MTi-3's own clock against trajectory time (seconds since t = 0 of the run):
//   tau(t) = tau0 + t * (1 + drift) + wander(t),
// wander(t) = the integral of a slow sinusoidal rate change w * sin(2 pi t / T + phi), so the rate
// error stays within drift +- w and tau is smooth and exactly invertible. tau is counted in seconds
// from the internal sample at or before t = 0 (tau0 in [0, one sample period)).
#pragma once

namespace armap::sim::detail {

class ImuClock {
 public:
  ImuClock() = default;
  ImuClock(double tau0_s, double drift_ppm, double wander_ppm, double wander_period_s, double wander_phase_rad);
  double tau(double t_s) const;
  // The trajectory time at which the IMU clock reads tau_s (Newton on the monotonic tau(t)).
  double t_of_tau(double tau_s) const;
  // tau(t) - tau0: what the clock adds between t = 0 and t.
  double advance(double t_s) const { return tau(t_s) - tau0_s_; }

 private:
  double rate(double t_s) const;

  double tau0_s_ = 0.0, drift_ = 0.0, wander_ = 0.0, period_s_ = 600.0, phase_ = 0.0;
};

}  // namespace armap::sim::detail
