// The office scene, its people, a ray caster and a walk, plus the rig's two lidars (rig.md
// nominal mountings with a small seeded error), for the tests that need a world.
#pragma once

#include <filesystem>
#include <memory>
#include <numbers>
#include <string>

#include "armap/types/pose.hpp"
#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/world/people.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/sim/sensors/rs16_simulator.hpp"
#include "armap/sim/world/scene.hpp"

namespace armap::sim::test {

inline constexpr TstUs kTestOrigin = 1'778'578'200'000'000;  // 2026-05-12T09:30:00Z

struct SimWorld {
  Scene scene;
  std::unique_ptr<PeopleModel> people;
  std::unique_ptr<RayCaster> caster;
  std::unique_ptr<OperatorTrajectory> trajectory;
};

// nullptr when the scene file is missing (the caller skips).
inline std::unique_ptr<SimWorld> make_world(const std::string& scene_name, double duration_s, std::uint64_t seed = 7) {
  const std::string path = scene_path(scene_name);
  if (!std::filesystem::exists(path)) return nullptr;
  auto w = std::make_unique<SimWorld>();
  w->scene = load_scene(path);
  w->people = std::make_unique<PeopleModel>(w->scene.people);
  w->caster = std::make_unique<RayCaster>(w->scene, *w->people);
  w->trajectory = std::make_unique<OperatorTrajectory>(w->scene, seed, duration_s);
  return w;
}

// lidar 0 = lidar_h (0.05, 0, 0.35), level; lidar 1 = lidar_t (0.12, 0, 0.20), pitch 25 deg;
// the true mounting is off the nominal by a few mm and a few tenths of a degree.
inline Rs16SimConfig lidar_config(int index, std::uint64_t seed = 11) {
  Rs16SimConfig c;
  c.lidar_index = static_cast<std::uint8_t>(index);
  const double d = std::numbers::pi / 180.0;
  if (index == 0) {
    c.T_base_lidar_true = Pose3d::from_xyz_rpy({0.053, -0.002, 0.348}, 0.2 * d, -0.3 * d, 0.4 * d);
    c.azimuth_phase_deg = 17.0;
    c.difop.lidar_ip = {192, 168, 1, 200};
    c.difop.msop_port = 6699;
    c.difop.difop_port = 7788;
  } else {
    c.T_base_lidar_true = Pose3d::from_xyz_rpy({0.118, 0.003, 0.204}, -0.3 * d, 25.2 * d, -0.2 * d);
    c.azimuth_phase_deg = 203.0;
    c.difop.lidar_ip = {192, 168, 1, 201};
    c.difop.msop_port = 6700;
    c.difop.difop_port = 7789;
  }
  c.vertical_angles_deg = rs16_unit_vertical_angles_deg(seed + static_cast<std::uint64_t>(index));
  return c;
}

}  // namespace armap::sim::test
