// How far along the route the operator is at time t: legs between standing points, each
// ramping up from rest and down to rest with quintic smoothsteps (so acceleration is C1 and the
// gait scaled by speed stays C2), cruising in between at a per-leg speed with a slow
// zero-mean wobble. Everything analytic.
#pragma once

#include <cstdint>
#include <vector>

namespace armap::sim {

struct RestPoint {
  double s_m = 0.0;     // distance along the (unrolled) route
  double rest_s = 0.0;  // how long the operator stands there
  int waypoint_index = -1;
};

class SpeedProfile {
 public:
  struct Leg {
    double t_start_s = 0.0;  // leaves (speed starts rising)
    double duration_s = 0.0;
    double s_start_m = 0.0, length_m = 0.0;
    double cruise_m_s = 0.0, ramp_s = 0.0;
    double wobble = 0.0;  // relative speed wobble amplitude
    int wobble_cycles = 1;
  };

  SpeedProfile() = default;
  // rests: the standing points in walking order, the first at s = 0 (where the walk starts).
  // The last rest lasts forever if final_rest_forever, else the walk cruises on after the last leg.
  SpeedProfile(const std::vector<RestPoint>& rests, double cruise_m_s, double ramp_s, std::uint64_t seed);

  // Distance and speed at t_s (t_s >= 0).
  void evaluate(double t_s, double& s_m, double& v_m_s) const;
  const std::vector<Leg>& legs() const { return legs_; }

 private:
  std::vector<Leg> legs_;
};

}  // namespace armap::sim
