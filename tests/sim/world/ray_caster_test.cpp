// RayCaster against independent analytic intersections: a plane, a rotated box, a faceted
// cylinder (and its true circle), a walking person; packets equal single rays; determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "armap/sim/common/random.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/sim/world/scene.hpp"
#include "scene_test_util.hpp"

namespace armap::sim {
namespace {

// Hits are refined against double-precision planes through float vertices: agreement is
// limited by float rounding of coordinates of a few metres (~1e-6 m); 1e-4 m is the brief.
constexpr double kTolM = 1e-4;

Eigen::Vector3d random_unit(Random& rng) {
  const double z = rng.uniform(-1.0, 1.0), a = rng.uniform(0.0, 2.0 * std::numbers::pi), r = std::sqrt(1.0 - z * z);
  return {r * std::cos(a), r * std::sin(a), z};
}

struct World {
  Scene scene;
  PeopleModel people;
  RayCaster caster;
  explicit World(const std::string& yaml_path)
      : scene(load_scene(yaml_path)), people(scene.people), caster(scene, people) {}
};

TEST(RayCaster, PlaneMatchesAnalytic) {
  World w(test::write_temp_scene(
      "plane", test::minimal_scene("  - slab: {min: [-50, -50], max: [50, 50], z_m: [-0.2, 0.0], material: m}\n")));
  Random rng(1);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d o(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0.5, 2.0));
    Eigen::Vector3d d = random_unit(rng);
    RayHit hit;
    const bool got = w.caster.cast(o, d, 30.0, 0.0, hit);
    const double expected = d.z() < 0.0 ? o.z() / -d.z() : std::numeric_limits<double>::infinity();
    ASSERT_EQ(got, expected <= 30.0) << i;
    if (!got) continue;
    ++hits;
    EXPECT_NEAR(hit.range_m, expected, kTolM);
    EXPECT_NEAR(hit.normal.z(), 1.0, 1e-9);
    EXPECT_DOUBLE_EQ(hit.reflectivity, 42.0);
    EXPECT_FALSE(hit.dynamic);
  }
  EXPECT_GT(hits, 800);
}

// Slab method in the box's own frame.
double box_entry(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& centre,
                 const Eigen::Vector3d& half, double yaw, Eigen::Vector3d& normal) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d ol = R.transpose() * (o - centre), dl = R.transpose() * d;
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(dl[k]) < 1e-15) {
      if (std::abs(ol[k]) > half[k]) return -1.0;
      continue;
    }
    double a = (-half[k] - ol[k]) / dl[k], b = (half[k] - ol[k]) / dl[k];
    if (a > b) std::swap(a, b);
    if (a > t0) {
      t0 = a;
      axis = k;
    }
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t0 <= 0.0) return -1.0;
  Eigen::Vector3d nl = Eigen::Vector3d::Zero();
  nl[axis] = dl[axis] > 0 ? -1.0 : 1.0;
  normal = R * nl;
  return t0;
}

TEST(RayCaster, RotatedBoxMatchesAnalytic) {
  World w(test::write_temp_scene(
      "box", test::minimal_scene(
                 "  - box: {centre: [3, 1], size_m: [2, 1.5, 1.2], base_z_m: 0.4, yaw_deg: 30, material: m}\n")));
  const Eigen::Vector3d centre(3, 1, 1.0), half(1.0, 0.75, 0.6);
  Random rng(2);
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d o(rng.uniform(-3, 0), rng.uniform(-3, 4), rng.uniform(0.0, 2.5));
    // Aim near the box so most rays hit, some graze past.
    const Eigen::Vector3d target =
        centre + Eigen::Vector3d(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-0.8, 0.8));
    const Eigen::Vector3d d = (target - o).normalized();
    Eigen::Vector3d n_expected;
    const double expected = box_entry(o, d, centre, half, 30.0 * std::numbers::pi / 180.0, n_expected);
    RayHit hit;
    const bool got = w.caster.cast(o, d, 50.0, 0.0, hit);
    // Rays within float rounding of an edge may go either way.
    if (got != (expected > 0.0)) {
      const double e2 = box_entry(o, d, centre, half * (1.0 + 1e-6), 30.0 * std::numbers::pi / 180.0, n_expected);
      const double e3 = box_entry(o, d, centre, half * (1.0 - 1e-6), 30.0 * std::numbers::pi / 180.0, n_expected);
      EXPECT_NE(e2 > 0.0, e3 > 0.0) << "ray " << i << " disagrees away from an edge";
      continue;
    }
    if (!got) continue;
    ++hits;
    EXPECT_NEAR(hit.range_m, expected, kTolM) << i;
    EXPECT_LT(hit.normal.dot(d), 0.0);
    EXPECT_NEAR(hit.normal.norm(), 1.0, 1e-12);
  }
  EXPECT_GT(hits, 1000);
}

TEST(RayCaster, CylinderMatchesFacetedPrismAndCircle) {
  const double r = 0.3, height = 3.0;
  const Eigen::Vector2d c(2.0, 0.5);
  World w(test::write_temp_scene(
      "cyl", test::minimal_scene("  - cylinder: {centre: [2.0, 0.5], radius_m: 0.3, height_m: 3.0, material: m}\n")));
  // The mesh's polygon (sim/world/src/mesh_builder.cpp): n sides, vertices at angle 2 pi k / n
  // on radius 2r / (1 + cos(pi / n)), n the smallest >= 8 keeping r tan^2(pi / 2n) <= 2 mm.
  int n = 8;
  while (r * std::pow(std::tan(std::numbers::pi / (2.0 * n)), 2) > 0.002) ++n;
  const double r_vertex = 2.0 * r / (1.0 + std::cos(std::numbers::pi / n));
  Random rng(3);
  int hits = 0;
  for (int i = 0; i < 3000; ++i) {
    const double az = rng.uniform(0.0, 2.0 * std::numbers::pi), dist = rng.uniform(0.6, 8.0);
    const Eigen::Vector3d o(c.x() + dist * std::cos(az), c.y() + dist * std::sin(az), rng.uniform(0.2, 2.8));
    const double ta = rng.uniform(0.0, 2.0 * std::numbers::pi), tr = rng.uniform(0.0, 0.25);  // inside the polygon
    const Eigen::Vector3d target(c.x() + tr * std::cos(ta), c.y() + tr * std::sin(ta), rng.uniform(0.3, 2.7));
    const Eigen::Vector3d d = (target - o).normalized();
    // Convex prism: entry is the latest entering side plane.
    double t_in = 0.0, t_out = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) {
      const double mid = 2.0 * std::numbers::pi * (k + 0.5) / n;
      const Eigen::Vector3d nrm(std::cos(mid), std::sin(mid), 0.0);
      const double offset = r_vertex * std::cos(std::numbers::pi / n) + nrm.head<2>().dot(c);
      const double denom = nrm.dot(d), dist_o = offset - nrm.dot(o);
      if (std::abs(denom) < 1e-15) continue;
      const double t = dist_o / denom;
      if (denom < 0)
        t_in = std::max(t_in, t);
      else
        t_out = std::min(t_out, t);
    }
    ASSERT_LT(t_in, t_out);  // aimed inside the inscribed circle: always a hit
    RayHit hit;
    ASSERT_TRUE(w.caster.cast(o, d, 50.0, 0.0, hit)) << i;
    ++hits;
    EXPECT_NEAR(hit.range_m, t_in, kTolM) << i;
    // And the faceting stays within 2 mm (< the 5 mm the brief allows) of the true circle.
    const Eigen::Vector3d p = o + hit.range_m * d;
    EXPECT_NEAR((p.head<2>() - c).norm(), r, 0.0021);
    EXPECT_LE(p.z(), height);
  }
  EXPECT_EQ(hits, 3000);
}

TEST(RayCaster, StaticHitsNameTheirMaterialAndNoPerson) {
  // Two slabs of two materials side by side: each hit names the one it landed on (the camera
  // textures surfaces by it), and its reflectivity is that material's.
  World w(test::write_temp_scene(
      "two_materials", "name: t\nmaterials:\n  - {name: a, reflectivity: 10}\n  - {name: b, reflectivity: 70}\n"
                       "geometry:\n"
                       "  - slab: {min: [-5, -5], max: [0, 5], z_m: [-0.2, 0.0], material: a}\n"
                       "  - slab: {min: [0, -5], max: [5, 5], z_m: [-0.2, 0.0], material: b}\n"
                       "route:\n  loop_back_to_start: false\n  waypoints: [[0, 0], [1, 0]]\n"));
  for (double x : {-3.0, -0.5, 0.5, 3.0}) {
    RayHit hit;
    ASSERT_TRUE(w.caster.cast(Eigen::Vector3d(x, 0.3, 1.5), -Eigen::Vector3d::UnitZ(), 10.0, 0.0, hit)) << x;
    EXPECT_EQ(hit.material, x < 0 ? 0 : 1) << x;
    EXPECT_DOUBLE_EQ(hit.reflectivity, x < 0 ? 10.0 : 70.0) << x;
    EXPECT_EQ(hit.person, -1);
    EXPECT_FALSE(hit.dynamic);
  }
}

TEST(RayCaster, WalkingPersonMatchesAnalyticCylinder) {
  // A person walking +x from (5, 0) at 1 m/s, 0.25 m radius, 1.7 m tall; nothing else.
  World w(test::write_temp_scene(
      "person", test::minimal_scene("  - slab: {min: [-1, -1], max: [0, 0], z_m: [-0.2, 0.0], material: m}\n",
                                    "people:\n  - {id: p, radius_m: 0.25, height_m: 1.7, speed_m_s: 1.0, "
                                    "reflectivity: 17, path: [[5, 0], [9, 0]]}\n")));
  Random rng(4);
  int side = 0, top = 0;
  for (int i = 0; i < 2000; ++i) {
    const double t = rng.uniform(0.0, 3.0);
    const Eigen::Vector2d centre(5.0 + t, 0.0);
    const bool from_above = i % 4 == 0;
    const Eigen::Vector3d o = from_above
                                  ? Eigen::Vector3d(centre.x() + rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), 2.5)
                                  : Eigen::Vector3d(rng.uniform(0.0, 2.0), rng.uniform(-2, 2), rng.uniform(0.2, 1.6));
    const Eigen::Vector3d target(centre.x() + rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0.0, 1.7));
    const Eigen::Vector3d d = (target - o).normalized();
    // Independent reference: entry into the infinite cylinder, then the top disc.
    double expected = -1.0;
    Eigen::Vector3d n_exp = Eigen::Vector3d::Zero();
    const Eigen::Vector2d po = o.head<2>() - centre, dd = d.head<2>();
    const double qa = dd.squaredNorm(), qb = 2.0 * po.dot(dd), qc = po.squaredNorm() - 0.0625;
    const double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      const double s = (-qb - std::sqrt(disc)) / (2 * qa);
      const double z = o.z() + s * d.z();
      if (s > 0 && z >= 0 && z <= 1.7) {
        expected = s;
        n_exp << (po + s * dd) / 0.25, 0.0;
      }
    }
    if (expected < 0 && o.z() > 1.7 && d.z() < 0) {
      const double s = (1.7 - o.z()) / d.z();
      if ((po + s * dd).norm() <= 0.25) {
        expected = s;
        n_exp = Eigen::Vector3d::UnitZ();
      }
    }
    RayHit hit;
    const bool got = w.caster.cast(o, d, 50.0, t, hit);
    if (expected < 0) {
      EXPECT_TRUE(!got || !hit.dynamic) << i;
      continue;
    }
    ASSERT_TRUE(got) << i;
    EXPECT_TRUE(hit.dynamic);
    EXPECT_NEAR(hit.range_m, expected, 1e-9) << i;
    EXPECT_NEAR((hit.normal - n_exp).norm(), 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(hit.reflectivity, 17.0);
    EXPECT_EQ(hit.person, 0);
    (n_exp.z() > 0.5 ? top : side) += 1;
  }
  EXPECT_GT(side, 500);
  EXPECT_GT(top, 50);
  // Static-only casting ignores the person; a sensor inside a person sees out.
  RayHit hit;
  EXPECT_FALSE(w.caster.cast_static({0, 0, 1}, {1, 0, 0}, 50.0, hit));
  EXPECT_FALSE(w.caster.cast({5.0, 0.0, 1.0}, {1, 0, 0}, 50.0, 0.0, hit));
}

TEST(RayCaster, MaxRangeIsHonoured) {
  World w(test::write_temp_scene("range",
                                 test::minimal_scene("  - box: {centre: [10, 0], size_m: [1, 10, 3], material: m}\n")));
  RayHit hit;
  EXPECT_FALSE(w.caster.cast({0, 0, 1}, {1, 0, 0}, 9.49, 0.0, hit));
  ASSERT_TRUE(w.caster.cast({0, 0, 1}, {1, 0, 0}, 9.51, 0.0, hit));
  EXPECT_NEAR(hit.range_m, 9.5, 1e-6);
}

class BuiltInScene : public ::testing::TestWithParam<const char*> {};

TEST_P(BuiltInScene, FanEqualsSingleRaysAndIsDeterministic) {
  const Scene scene = load_scene(scene_path(GetParam()));
  const PeopleModel people(scene.people);
  const RayCaster a(scene, people), b(scene, people);
  Random rng(5);
  std::vector<Eigen::Vector3d> dirs(16);
  std::vector<double> times(16);
  std::vector<RayHit> fan(16);
  std::vector<std::uint8_t> got(16);
  int dynamic = 0;
  for (int f = 0; f < 3000; ++f) {
    const double t = rng.uniform(0.0, 60.0);
    // From corridor-ish points along the route, where people walk.
    const auto& wp = scene.route.waypoints[static_cast<std::size_t>(f) % scene.route.waypoints.size()].xy;
    const Eigen::Vector3d o(wp.x(), wp.y(), 1.6);
    for (int i = 0; i < 16; ++i) {
      dirs[static_cast<std::size_t>(i)] = random_unit(rng);
      times[static_cast<std::size_t>(i)] = t + 3e-6 * i;
    }
    a.cast_fan(o, dirs.data(), times.data(), 16, 150.0, fan.data(), got.data());
    for (std::size_t i = 0; i < 16; ++i) {
      RayHit h1, h2;
      const bool g1 = a.cast(o, dirs[i], 150.0, times[i], h1);
      const bool g2 = b.cast(o, dirs[i], 150.0, times[i], h2);
      ASSERT_EQ(g1, g2);
      ASSERT_EQ(g1, got[i] != 0);
      if (!g1) continue;
      // Two casters built from one scene: bit for bit.
      EXPECT_EQ(h1.range_m, h2.range_m);
      EXPECT_EQ(h1.normal, h2.normal);
      EXPECT_EQ(h1.dynamic, fan[i].dynamic);
      EXPECT_NEAR(h1.range_m, fan[i].range_m, 1e-6);
      dynamic += h1.dynamic ? 1 : 0;
    }
  }
  EXPECT_GT(dynamic, 0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, BuiltInScene, ::testing::Values("office", "campus", "outdoor"));

}  // namespace
}  // namespace armap::sim
