#include "submap_pair.hpp"

#include <cmath>
#include <numbers>

#include "armap/sim/common/random.hpp"
#include "armap/sim/sensors/rs16_simulator.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/world/people.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/sim/world/scene.hpp"

namespace armap::gicp::bench {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// One revolution: 1800 azimuths (0.2 deg at 600 rpm) x the 16 lasers, in the lidar frame.
std::vector<Eigen::Vector3d> rs16_directions() {
  std::vector<Eigen::Vector3d> dirs;
  dirs.reserve(1800 * 16);
  for (int a = 0; a < 1800; ++a) {
    const double az = 2.0 * std::numbers::pi * a / 1800.0;
    for (const double el_deg : sim::kRs16NominalVerticalAnglesDeg) {
      const double el = el_deg * kDeg;
      dirs.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }
  return dirs;
}

// The rig's nominal mounts (firmware_config/rig.yaml): lidar_h level, lidar_t pitched 25 deg.
const Pose3d kMounts[] = {Pose3d::from_xyz_rpy({0.05, 0.0, 0.35}, 0.0, 0.0, 0.0),
                          Pose3d::from_xyz_rpy({0.12, 0.0, 0.20}, 0.0, 25.0 * kDeg, 0.0)};

std::vector<Eigen::Vector3f> cast_submap(const sim::OperatorTrajectory& walk, const sim::RayCaster& caster,
                                         double middle_s, const SubmapPairSpec& spec, sim::Random& rng) {
  const std::vector<Eigen::Vector3d> local = rs16_directions();
  const Pose3d T_sub_world = walk.pose(middle_s).inverse();
  std::vector<Eigen::Vector3d> dirs(local.size());
  std::vector<double> times(local.size());
  std::vector<sim::RayHit> hits(local.size());
  std::vector<std::uint8_t> got(local.size());
  std::vector<Eigen::Vector3f> out;
  const int poses = static_cast<int>(std::lround(spec.span_s / spec.pose_step_s)) + 1;
  for (int k = 0; k < poses; ++k) {
    const double t = middle_s - 0.5 * spec.span_s + k * spec.pose_step_s;
    for (const Pose3d& mount : kMounts) {
      const Pose3d T_world_lidar = walk.pose(t) * mount;
      const Pose3d T_sub_lidar = T_sub_world * T_world_lidar;
      const Eigen::Matrix3d R = T_world_lidar.rotation_matrix();
      for (std::size_t i = 0; i < local.size(); ++i) {
        dirs[i] = R * local[i];
        times[i] = t;
      }
      for (std::size_t i = 0; i < dirs.size(); i += 16) {
        caster.cast_fan(T_world_lidar.translation(), &dirs[i], &times[i], 16, 100.0, &hits[i], &got[i]);
      }
      for (std::size_t i = 0; i < local.size(); ++i) {
        if (!got[i]) continue;
        const double range = hits[i].range_m + spec.range_noise_m * rng.normal();
        if (range < 0.4) continue;  // the RS-16's minimum range
        out.push_back((T_sub_lidar * (range * local[i])).cast<float>());
      }
    }
  }
  return out;
}

}  // namespace

SubmapPair make_submap_pair(const SubmapPairSpec& spec) {
  const sim::Scene scene = sim::load_scene(sim::scene_path(spec.scene));
  const sim::PeopleModel people(scene.people);
  const sim::RayCaster caster(scene, people);
  const double duration = spec.target_time_s + spec.revisit_after_s + spec.revisit_window_s + spec.span_s;
  const sim::OperatorTrajectory walk(scene, spec.seed, duration);

  SubmapPair pair;
  pair.target_time_s = spec.target_time_s;
  const Eigen::Vector3d here = walk.pose(spec.target_time_s).translation();
  double best = 1e9;
  for (double t = spec.target_time_s + spec.revisit_after_s; t <= spec.target_time_s + spec.revisit_after_s + spec.revisit_window_s;
       t += 0.05) {
    const double d = (walk.pose(t).translation() - here).norm();
    if (d < best) {
      best = d;
      pair.source_time_s = t;
    }
  }
  sim::Random rng(spec.seed, "gicp_bench_range_noise");
  pair.target = cast_submap(walk, caster, pair.target_time_s, spec, rng);
  pair.source = cast_submap(walk, caster, pair.source_time_s, spec, rng);
  pair.T_target_source = walk.pose(pair.target_time_s).inverse() * walk.pose(pair.source_time_s);
  pair.revisit_distance_m = best;
  return pair;
}

}  // namespace armap::gicp::bench
