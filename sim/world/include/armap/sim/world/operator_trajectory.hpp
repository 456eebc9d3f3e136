// The operator's walk: a smooth (C2) path through the route's waypoints, walked at ~1.2 m/s with
// gait (vertical bob, lateral sway, yaw wobble, small roll/pitch), stopping at the route's stops.
//
// Everything is a smooth function of time, so the IMU signals (angular velocity, specific force)
// derived from it are consistent with the poses the lidars are simulated at.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "armap/types/pose.hpp"
#include "armap/sim/world/scene.hpp"

namespace armap::sim {

struct Kinematics {
  Pose3d T_world_base;
  Eigen::Vector3d velocity_world = Eigen::Vector3d::Zero();       // m/s
  Eigen::Vector3d omega_base = Eigen::Vector3d::Zero();           // rad/s, body frame (what a gyro reads)
  Eigen::Vector3d specific_force_base = Eigen::Vector3d::Zero();  // m/s^2, body frame, R^T (a - g)
};

struct StopInterval {
  double t_begin_s = 0.0;  // speed reaches zero
  double t_end_s = 0.0;    // speed starts rising again
  int waypoint_index = 0;
};

class OperatorTrajectory {
 public:
  // Gait phases, small amplitude variations and speed fluctuations are drawn from `seed`.
  OperatorTrajectory(const Scene& scene, std::uint64_t seed, double duration_s);

  double duration_s() const { return duration_s_; }
  // T_world_base at t_s seconds after the start (t in [0, duration]; clamped outside).
  Pose3d pose(double t_s) const;
  // Pose plus derivatives (central differences, h = 1 ms, on the smooth pose function).
  Kinematics kinematics(double t_s) const;
  // Where the operator stands still (camera captures happen inside these).
  const std::vector<StopInterval>& stops() const { return stops_; }
  // Distance walked up to t_s.
  double distance_m(double t_s) const;

 private:
  // Path, speed profile and gait live in operator_trajectory.cpp; shared so copies are cheap.
  struct Impl;
  std::shared_ptr<const Impl> impl_;
  double duration_s_ = 0.0;
  std::vector<StopInterval> stops_;
};

}  // namespace armap::sim
