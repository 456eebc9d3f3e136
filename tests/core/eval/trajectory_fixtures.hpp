// Synthetic trajectories with known geometry for the eval tests, and a seeded random pose source
// (std::mt19937, so every run and every machine draws the same poses).
#pragma once

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "armap/eval/trajectory.hpp"

namespace armap::eval::test {

inline Eigen::Quaterniond random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  // A normalised 4-D Gaussian is uniform on the unit quaternions.
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

inline Eigen::Vector3d random_vector(std::mt19937& rng, double half_range) {
  std::uniform_real_distribution<double> u(-half_range, half_range);
  return {u(rng), u(rng), u(rng)};
}

inline Pose3d random_pose(std::mt19937& rng, double half_range_m) {
  return {random_rotation(rng), random_vector(rng, half_range_m)};
}

inline Eigen::Quaterniond yaw(double rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()));
}

// Samples pose_at(t) at rate_hz from t0_s for duration_s (inclusive of both ends).
inline std::vector<StampedPose> sample(double t0_s, double duration_s, double rate_hz,
                                       const std::function<Pose3d(double)>& pose_at) {
  std::vector<StampedPose> out;
  const auto n = static_cast<std::size_t>(std::llround(duration_s * rate_hz));
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = t0_s + static_cast<double>(k) / rate_hz;
    out.push_back({t, pose_at(t - t0_s)});
  }
  return out;
}

// A walk-like path: a 2-D Lissajous loop with height and roll/pitch wobble, heading along the
// motion (a curved, non-planar path so no alignment is degenerate).
inline Pose3d wobbly_walk(double t) {
  const Eigen::Vector3d p(8.0 * std::sin(0.11 * t), 5.0 * std::sin(0.23 * t), 0.3 * std::sin(0.7 * t));
  const Eigen::AngleAxisd heading(std::atan2(5.0 * 0.23 * std::cos(0.23 * t), 8.0 * 0.11 * std::cos(0.11 * t)),
                                  Eigen::Vector3d::UnitZ());
  const Eigen::AngleAxisd pitch(0.05 * std::sin(1.9 * t), Eigen::Vector3d::UnitY());
  const Eigen::AngleAxisd roll(0.04 * std::cos(1.7 * t), Eigen::Vector3d::UnitX());
  return {Eigen::Quaterniond(heading * pitch * roll), p};
}

// Pairs from two equally stamped sequences (no interpolation involved).
inline std::vector<PosePair> zip(const std::vector<StampedPose>& est, const std::vector<StampedPose>& ref) {
  std::vector<PosePair> out;
  for (std::size_t k = 0; k < est.size() && k < ref.size(); ++k) out.push_back({ref[k].t_s, est[k].pose, ref[k].pose});
  return out;
}

inline double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace armap::eval::test
