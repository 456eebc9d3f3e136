// The built-in scenes are walkable as written: the operator keeps >= 0.5 m from all static
// geometry along the whole route (through doors, never through walls), and people walk in free
// space. Checked with the ray caster: 72 horizontal rays at several heights.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "armap/sim/world/operator_trajectory.hpp"
#include "armap/sim/world/people.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/sim/world/scene.hpp"

namespace armap::sim {
namespace {

// Nearest static geometry around (x, y) at the given heights above the floor; 72 directions
// are 5 deg apart, so at 0.5 m they miss nothing wider than 4.4 cm (the thinnest pole is 12 cm).
double horizontal_clearance(const RayCaster& caster, const Eigen::Vector2d& xy, std::initializer_list<double> heights) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const double z : heights)
    for (int k = 0; k < 72; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 72.0;
      RayHit hit;
      if (caster.cast_static({xy.x(), xy.y(), z}, {std::cos(a), std::sin(a), 0.0}, 5.0, hit))
        nearest = std::min(nearest, hit.range_m);
    }
  return nearest;
}

class SceneClearance : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    scene_ = load_scene(scene_path(GetParam()));
    people_ = std::make_unique<PeopleModel>(scene_.people);
    no_people_ = std::make_unique<PeopleModel>(std::vector<PersonSpec>{});
    caster_ = std::make_unique<RayCaster>(scene_, *no_people_);
  }
  Scene scene_;
  std::unique_ptr<PeopleModel> people_, no_people_;
  std::unique_ptr<RayCaster> caster_;
};

TEST_P(SceneClearance, RouteKeepsHalfAMetreFromStaticGeometry) {
  // Two laps' worth at most; every 0.2 s is every ~24 cm of walking.
  const OperatorTrajectory traj(scene_, 1, 260.0);
  double worst = std::numeric_limits<double>::infinity();
  double worst_t = 0.0;
  for (double t = 0.0; t <= traj.duration_s(); t += 0.2) {
    const Eigen::Vector2d xy = traj.pose(t).translation().head<2>();
    // Feet to head height: shins, hips, the backpack, the lidars' height.
    const double c = horizontal_clearance(*caster_, xy, {0.1, 0.5, 0.9, 1.3, 1.7});
    if (c < worst) {
      worst = c;
      worst_t = t;
    }
  }
  EXPECT_GE(worst, 0.5) << "closest approach at t = " << worst_t << " s, at "
                        << traj.pose(worst_t).translation().transpose();
  // The base stays inside the interior.
  for (double t = 0.0; t <= traj.duration_s(); t += 1.0) {
    const Eigen::Vector3d p = traj.pose(t).translation();
    EXPECT_TRUE((p.array() > scene_.interior_min.array()).all() && (p.array() < scene_.interior_max.array()).all())
        << t;
  }
}

TEST_P(SceneClearance, PeopleWalkInFreeSpace) {
  for (std::size_t i = 0; i < people_->size(); ++i) {
    const PersonSpec& spec = people_->spec(i);
    double length = 0.0;
    for (std::size_t k = 1; k < spec.path.size(); ++k) length += (spec.path[k] - spec.path[k - 1]).norm();
    const double period = 2.0 * length / spec.speed_m_s;
    double worst = std::numeric_limits<double>::infinity();
    for (double t = spec.start_delay_s; t <= spec.start_delay_s + period; t += 0.1) {
      const PersonState s = people_->state(i, t);
      worst = std::min(worst, horizontal_clearance(*caster_, s.xy, {0.1, 0.9, 1.5}));
    }
    EXPECT_GE(worst, spec.radius_m + 0.05) << spec.id;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneClearance, ::testing::Values("office", "campus", "outdoor", "twin_rooms", "repeating_bays"));

}  // namespace
}  // namespace armap::sim
