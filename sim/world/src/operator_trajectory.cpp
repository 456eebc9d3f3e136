#include "armap/sim/world/operator_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "armap/sim/common/random.hpp"
#include "corner_pace.hpp"
#include "route_spline.hpp"
#include "speed_profile.hpp"

namespace armap::sim {
namespace {

constexpr double kGravity = 9.80665;
// Time to reach cruise speed from rest (and back): people take ~2-3 steps to get going.
constexpr double kRampS = 1.8;
constexpr double kDerivativeStepS = 1e-3;
// Lateral acceleration people accept when turning while walking (they slow down for more).
constexpr double kTurnLateralAccelM_S2 = 0.9;

}  // namespace

// Gait: all terms are sinusoids of the gait phase (distance / step length), so they freeze
// when the operator stands, with amplitudes scaled by speed / cruise speed (zero standing).
struct GaitParameters {
  double step_length_m = 0.7;
  double bob_m = 0.02;       // vertical, once per step
  double sway_m = 0.015;     // lateral, once per stride (two steps)
  double yaw_rad = 0.03;     // torso twist, once per stride
  double roll_rad = 0.017;   // once per stride
  double pitch_rad = 0.012;  // once per step
  double phase_bob = 0.0, phase_sway = 0.0, phase_yaw = 0.0, phase_roll = 0.0, phase_pitch = 0.0;
};

struct OperatorTrajectory::Impl {
  RouteSpline path;
  CornerPace pace;  // the profile runs on pace distance sigma, slower in turns
  SpeedProfile profile;
  GaitParameters gait;
  double base_height_m = 1.3;
  double cruise_m_s = 1.2;

  // Distance along the unrolled path and speed along it at t.
  void walk(double t_s, double& s, double& v) const {
    double sigma = 0.0, sigma_rate = 0.0;
    profile.evaluate(t_s, sigma, sigma_rate);
    const double lap_sigma = pace.lap_sigma();
    const double lap = path.closed() ? std::floor(sigma / lap_sigma) : 0.0;
    const double s_in_lap = pace.s_of_sigma(sigma - lap * lap_sigma);
    s = lap * path.length_m() + s_in_lap;
    v = sigma_rate / pace.weight(s_in_lap);
  }

  Pose3d pose_at(double t_s) const {
    double s = 0.0, v = 0.0;
    walk(t_s, s, v);
    Eigen::Vector2d p, tangent;
    path.evaluate(s, p, tangent);
    const double scale = v / cruise_m_s;
    const double step_phase = 2.0 * std::numbers::pi * s / gait.step_length_m;  // one cycle per step
    const double stride_phase = 0.5 * step_phase;                               // one cycle per two steps
    const double bob = scale * gait.bob_m * std::cos(step_phase + gait.phase_bob);
    const double sway = scale * gait.sway_m * std::sin(stride_phase + gait.phase_sway);
    const double yaw =
        std::atan2(tangent.y(), tangent.x()) + scale * gait.yaw_rad * std::sin(stride_phase + gait.phase_yaw);
    const double roll = scale * gait.roll_rad * std::sin(stride_phase + gait.phase_roll);
    const double pitch = scale * gait.pitch_rad * std::sin(step_phase + gait.phase_pitch);
    const Eigen::Vector2d left(-tangent.y(), tangent.x());
    const Eigen::Vector2d xy = p + sway * left;
    return Pose3d::from_xyz_rpy({xy.x(), xy.y(), base_height_m + bob}, roll, pitch, yaw);
  }
};

OperatorTrajectory::OperatorTrajectory(const Scene& scene, std::uint64_t seed, double duration_s)
    : duration_s_(duration_s) {
  const RouteSpec& route = scene.route;
  if (route.waypoints.size() < 2) throw std::invalid_argument("the scene's route needs at least 2 waypoints");
  auto impl = std::make_shared<Impl>();
  std::vector<Eigen::Vector2d> polygon;
  for (const auto& w : route.waypoints) polygon.push_back(w.xy);
  impl->path = RouteSpline(polygon, route.loop_back_to_start);
  impl->pace = CornerPace(impl->path, route.cruise_speed_m_s, kTurnLateralAccelM_S2);
  impl->base_height_m = scene.base_height_m;
  impl->cruise_m_s = route.cruise_speed_m_s;

  Random rng(seed, "operator_gait");
  GaitParameters& g = impl->gait;
  g.step_length_m *= rng.uniform(0.95, 1.05);
  g.bob_m *= rng.uniform(0.85, 1.15);
  g.sway_m *= rng.uniform(0.85, 1.15);
  g.yaw_rad *= rng.uniform(0.85, 1.15);
  g.roll_rad *= rng.uniform(0.85, 1.15);
  g.pitch_rad *= rng.uniform(0.85, 1.15);
  g.phase_bob = rng.uniform(0.0, 2.0 * std::numbers::pi);
  g.phase_sway = rng.uniform(0.0, 2.0 * std::numbers::pi);
  // Torso twist and roll follow the stride, with a little individual lag.
  g.phase_yaw = g.phase_sway + rng.uniform(-0.4, 0.4);
  g.phase_roll = g.phase_sway + rng.uniform(-0.4, 0.4);
  g.phase_pitch = g.phase_bob + rng.uniform(-0.5, 0.5);

  // Standing points along the unrolled route (in pace distance), lap after lap until past the
  // duration.
  const double lap_m = impl->pace.lap_sigma();
  std::vector<RestPoint> rests;
  auto add_rest = [&rests](RestPoint r) {
    // Two stops at one spot are one longer stop (a leg needs a length).
    if (!rests.empty() && r.s_m - rests.back().s_m < 1e-6) {
      rests.back().rest_s += r.rest_s;
      return;
    }
    rests.push_back(r);
  };
  rests.push_back({0.0, route.waypoints.front().stop_s, 0});
  const double slowest_m_s = 0.9 * route.cruise_speed_m_s;
  const int laps = route.loop_back_to_start
                       ? std::max(1, static_cast<int>(std::ceil(std::max(duration_s, 1.0) * slowest_m_s / lap_m)) + 1)
                       : 1;
  for (int lap = 0; lap < laps; ++lap) {
    for (std::size_t i = 1; i < route.waypoints.size(); ++i)
      if (route.waypoints[i].stop_s > 0.0)
        add_rest({lap * lap_m + impl->pace.sigma_of_s(impl->path.vertex_arc_m(i)), route.waypoints[i].stop_s,
                  static_cast<int>(i)});
    if (route.loop_back_to_start) {
      // Back at the start: stop there again only if waypoint 0 asks for it; the last lap's end
      // is always a rest so the profile is finite.
      const bool last = lap + 1 == laps;
      if (route.waypoints.front().stop_s > 0.0 || last)
        add_rest({(lap + 1) * lap_m, route.waypoints.front().stop_s, 0});
    } else {
      // rests.back() is the end of the route when the last waypoint has a stop.
      if (route.waypoints.back().stop_s <= 0.0) add_rest({lap_m, 0.0, static_cast<int>(route.waypoints.size() - 1)});
    }
  }
  impl->profile = SpeedProfile(rests, route.cruise_speed_m_s, kRampS, seed);

  // Stop intervals from the legs: a leg's end is where speed reaches zero.
  const auto& legs = impl->profile.legs();
  if (route.waypoints.front().stop_s > 0.0) stops_.push_back({0.0, route.waypoints.front().stop_s, 0});
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const double t_begin = legs[i].t_start_s + legs[i].duration_s;
    const double t_end = i + 1 < legs.size() ? legs[i + 1].t_start_s : t_begin + rests[i + 1].rest_s;
    if (t_begin >= duration_s) break;
    if (t_end > t_begin) stops_.push_back({t_begin, t_end, rests[i + 1].waypoint_index});
  }
  impl_ = std::move(impl);
}

Pose3d OperatorTrajectory::pose(double t_s) const { return impl_->pose_at(std::clamp(t_s, 0.0, duration_s_)); }

double OperatorTrajectory::distance_m(double t_s) const {
  double s = 0.0, v = 0.0;
  impl_->walk(std::clamp(t_s, 0.0, duration_s_), s, v);
  return s;
}

Kinematics OperatorTrajectory::kinematics(double t_s) const {
  // The pose function is smooth for all t (it stands before 0 and walks on past the duration),
  // so central differences are taken on it unclamped; h = 1 ms keeps truncation error ~1e-6
  // m/s^2 and rounding ~1e-8 m/s^2.
  const double t = std::clamp(t_s, 0.0, duration_s_), h = kDerivativeStepS;
  const Pose3d before = impl_->pose_at(t - h), now = impl_->pose_at(t), after = impl_->pose_at(t + h);
  Kinematics k;
  k.T_world_base = now;
  k.velocity_world = (after.translation() - before.translation()) / (2.0 * h);
  const Eigen::Vector3d accel_world = (after.translation() - 2.0 * now.translation() + before.translation()) / (h * h);
  k.omega_base = so3_log(before.rotation().conjugate() * after.rotation()) / (2.0 * h);
  k.specific_force_base = now.rotation().conjugate() * (accel_world - Eigen::Vector3d(0.0, 0.0, -kGravity));
  return k;
}

}  // namespace armap::sim
