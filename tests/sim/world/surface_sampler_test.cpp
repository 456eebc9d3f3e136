// Ground-truth surface samples: on the mesh, covering every visible face within the spacing,
// and leaving out what nobody inside can see.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include "armap/sim/common/random.hpp"
#include "armap/sim/world/scene.hpp"
#include "armap/sim/world/surface_sampler.hpp"
#include "scene_test_util.hpp"

namespace armap::sim {
namespace {

// Nearest-sample lookup on a hash grid of cell = spacing.
class SampleGrid {
 public:
  SampleGrid(const std::vector<Eigen::Vector3f>& pts, double cell) : pts_(pts), cell_(cell) {
    for (std::size_t i = 0; i < pts.size(); ++i) cells_[key(pts[i].cast<double>())].push_back(i);
  }
  double nearest(const Eigen::Vector3d& q) const {
    double best = std::numeric_limits<double>::infinity();
    const Eigen::Vector3i c = cell(q);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(pack(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (const auto i : it->second) best = std::min(best, (pts_[i].cast<double>() - q).norm());
        }
    return best;
  }

 private:
  Eigen::Vector3i cell(const Eigen::Vector3d& p) const { return (p / cell_).array().floor().cast<int>(); }
  static long long pack(const Eigen::Vector3i& c) {
    return (static_cast<long long>(c.x() + 100000) << 40) ^ (static_cast<long long>(c.y() + 100000) << 20) ^
           (c.z() + 100000);
  }
  long long key(const Eigen::Vector3d& p) const { return pack(cell(p)); }
  const std::vector<Eigen::Vector3f>& pts_;
  double cell_;
  std::unordered_map<long long, std::vector<std::size_t>> cells_;
};

// A 2 x 1 x 0.8 box on a 4 x 3 floor; interior up to 3 m.
std::string box_on_floor() {
  return test::write_temp_scene(
      "sampler_box",
      "name: t\ninterior: {min: [-2, -1.5, 0], max: [2, 1.5, 3]}\nmaterials: [{name: m, reflectivity: 1}]\n"
      "geometry:\n"
      "  - slab: {min: [-2, -1.5], max: [2, 1.5], z_m: [-0.2, 0.0], material: m}\n"
      "  - box: {centre: [0.2, 0.1], size_m: [2.0, 1.0, 0.8], material: m}\n"
      "route:\n  loop_back_to_start: false\n  waypoints: [[0, 0], [1, 0]]\n");
}

TEST(SurfaceSampler, BoxSamplesLieOnTheMeshAndCoverIt) {
  const Scene scene = load_scene(box_on_floor());
  const double spacing = 0.05;
  const SurfaceSamples s = sample_surfaces(scene, spacing);
  ASSERT_EQ(s.points.size(), s.normals.size());
  // Box spans x [-0.8, 1.2], y [-0.4, 0.6], z [0, 0.8].
  auto on_box = [](const Eigen::Vector3d& p, double tol) {
    const bool inside = p.x() > -0.8 - tol && p.x() < 1.2 + tol && p.y() > -0.4 - tol && p.y() < 0.6 + tol &&
                        p.z() > -tol && p.z() < 0.8 + tol;
    const bool on_face = std::abs(p.x() + 0.8) < tol || std::abs(p.x() - 1.2) < tol || std::abs(p.y() + 0.4) < tol ||
                         std::abs(p.y() - 0.6) < tol || std::abs(p.z() - 0.8) < tol;
    return inside && on_face;
  };
  std::size_t on_floor = 0, box = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Eigen::Vector3d p = s.points[i].cast<double>(), n = s.normals[i].cast<double>();
    ASSERT_NEAR(n.norm(), 1.0, 1e-6);
    if (std::abs(p.z()) < 1e-6) {
      ++on_floor;
      EXPECT_EQ(n, Eigen::Vector3d::UnitZ());
      // Not under the box.
      EXPECT_FALSE(p.x() > -0.8 && p.x() < 1.2 && p.y() > -0.4 && p.y() < 0.6) << p.transpose();
      EXPECT_TRUE(std::abs(p.x()) <= 2.0 && std::abs(p.y()) <= 1.5);
    } else {
      ++box;
      EXPECT_TRUE(on_box(p, 1e-6)) << p.transpose();
      EXPECT_GT(p.z(), 1e-6);  // no box bottom
    }
    EXPECT_GE(p.z(), -1e-6);  // no floor underside, no slab sides below the floor
  }
  // Visible area: floor 12 - 2 (under the box) = 10 m^2; box 2 + 2 * 0.8 * (2 + 1) = 6.8 m^2.
  EXPECT_NEAR(static_cast<double>(on_floor) * spacing * spacing, 10.0, 0.6);
  EXPECT_NEAR(static_cast<double>(box) * spacing * spacing, 6.8, 0.5);

  // Coverage: random points of the visible surfaces are within the spacing of a sample.
  const SampleGrid grid(s.points, spacing);
  Random rng(1);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    Eigen::Vector3d q;
    switch (i % 6) {
      case 0:
        q << rng.uniform(-0.8, 1.2), rng.uniform(-0.4, 0.6), 0.8;
        break;  // top
      case 1:
        q << -0.8, rng.uniform(-0.4, 0.6), rng.uniform(0.0, 0.8);
        break;  // sides
      case 2:
        q << 1.2, rng.uniform(-0.4, 0.6), rng.uniform(0.0, 0.8);
        break;
      case 3:
        q << rng.uniform(-0.8, 1.2), -0.4, rng.uniform(0.0, 0.8);
        break;
      case 4:
        q << rng.uniform(-0.8, 1.2), 0.6, rng.uniform(0.0, 0.8);
        break;
      default:
        do q << rng.uniform(-2, 2), rng.uniform(-1.5, 1.5), 0.0;
        while (q.x() > -0.8 && q.x() < 1.2 && q.y() > -0.4 && q.y() < 0.6);
    }
    worst = std::max(worst, grid.nearest(q));
  }
  EXPECT_LE(worst, spacing);
}

TEST(SurfaceSampler, SkipsFacesHiddenInsideJoinedWalls) {
  // An L of two walls meeting at a mitred corner and a third wall abutting the first (T).
  const Scene scene = load_scene(test::write_temp_scene(
      "sampler_walls",
      "name: t\ninterior: {min: [-5, -5, 0], max: [5, 5, 3]}\nmaterials: [{name: m, reflectivity: 1}]\n"
      "geometry:\n"
      "  - wall: {points: [[-3, 0], [3, 0], [3, 3]], thickness_m: 0.2, height_m: 3, material: m}\n"
      "  - wall: {points: [[0, 0], [0, -3]], thickness_m: 0.2, height_m: 3, material: m}\n"
      "route:\n  loop_back_to_start: false\n  waypoints: [[0, 1], [1, 1]]\n"));
  const SurfaceSamples s = sample_surfaces(scene, 0.05);
  ASSERT_GT(s.points.size(), 1000u);
  for (const auto& pf : s.points) {
    const Eigen::Vector3d p = pf.cast<double>();
    // Nothing strictly inside either wall's solid, and no wall tops (they are at 3 m, above the
    // scanner) or bottoms.
    const bool in_first = p.x() > -3 + 1e-4 && p.x() < 3.1 - 1e-4 && std::abs(p.y()) < 0.1 - 1e-4;
    const bool in_second = std::abs(p.x()) < 0.1 - 1e-4 && p.y() < -0.1 + 1e-4 && p.y() > -3 + 1e-4;
    EXPECT_FALSE(in_first || in_second) << p.transpose();
    EXPECT_GT(p.z(), 1e-6);
    EXPECT_LT(p.z(), 3.0 - 1e-6);
  }
  // The end cap of the abutting wall (at y = -0.1, inside the first wall's face) is gone: no
  // sample on the first wall's south face between x = -0.1 and 0.1.
  for (const auto& pf : s.points)
    EXPECT_FALSE(std::abs(pf.y() + 0.1f) < 1e-5f && std::abs(pf.x()) < 0.1f - 1e-4f) << pf.transpose();
}

// A floor reaching beyond the interior: only the part inside the interior or one of its openings
// (the street leaving a square) is in the truth.
TEST(SurfaceSampler, InteriorOpeningsAddTheSurfaceSeenThroughThem) {
  const std::string base =
      "name: t\ninterior: {min: [0, 0, 0], max: [2, 2, 3]}\nmaterials: [{name: m, reflectivity: 1}]\n"
      "geometry:\n  - slab: {min: [-2, -2], max: [4, 4], z_m: [-0.2, 0.0], material: m}\n"
      "route:\n  loop_back_to_start: false\n  waypoints: [[0.5, 0.5], [1.5, 0.5]]\n";
  auto floor_samples = [](const Scene& scene) {
    std::size_t n = 0, beyond = 0;
    for (const auto& p : sample_surfaces(scene, 0.1).points) {
      if (std::abs(p.z()) > 1e-6f) continue;
      ++n;
      beyond += p.x() > 2.0f;
    }
    return std::pair{n, beyond};
  };
  const auto [inside, none_beyond] = floor_samples(load_scene(test::write_temp_scene("sampler_interior", base)));
  EXPECT_EQ(none_beyond, 0u);
  const Scene opened = load_scene(test::write_temp_scene(
      "sampler_opening", base + "interior_openings:\n  - {min: [2, 0.5, 0], max: [4, 1.5, 3]}\n"));
  ASSERT_EQ(opened.interior_openings.size(), 1u);
  const auto [with_street, street] = floor_samples(opened);
  // The street: 2 m x 1 m of floor at 10 cm, about 200 samples more.
  EXPECT_GT(street, 150u);
  EXPECT_LT(street, 260u);
  EXPECT_EQ(with_street, inside + street);
  EXPECT_THROW(load_scene(test::write_temp_scene("sampler_bad_opening", base + "interior_openings:\n  - [2, 0.5]\n")),
               std::exception);
}

TEST(SurfaceSampler, BuiltInScenesStayWithinSize) {
  // Counting at 10 cm and scaling by (10 / 2)^2 estimates the 2 cm map. Outdoor's truth holds the
  // streets seen through the gaps and the set-back facade fronts too (~44 M: a ~0.9 GB map.ply).
  for (const auto& [name, max_points_2cm] :
       {std::pair{"office", 15e6}, std::pair{"campus", 40e6}, std::pair{"outdoor", 50e6}}) {
    const Scene scene = load_scene(scene_path(name));
    const SurfaceSamples s = sample_surfaces(scene, 0.1);
    const double estimate_2cm = static_cast<double>(s.points.size()) * 25.0;
    EXPECT_LT(estimate_2cm, max_points_2cm) << name;
    EXPECT_GT(s.points.size(), 10000u) << name;
    std::printf("%s: %zu samples at 10 cm, ~%.1f M at 2 cm\n", name, s.points.size(), estimate_2cm / 1e6);
  }
}

}  // namespace
}  // namespace armap::sim

namespace armap::sim {
namespace {

TEST(SurfaceSampler, ChunkedAndCountedAgreeWithTheWhole) {
  const Scene scene = load_scene(scene_path("office"));
  const SurfaceSamples whole = sample_surfaces(scene, 0.1);
  EXPECT_EQ(count_surface_samples(scene, 0.1), whole.points.size());
  std::size_t at = 0, chunks = 0;
  sample_surfaces_chunked(scene, 0.1, 50000, [&](const SurfaceSamples& chunk) {
    ASSERT_EQ(chunk.points.size(), chunk.normals.size());
    for (std::size_t i = 0; i < chunk.points.size(); ++i, ++at) {
      ASSERT_EQ(chunk.points[i], whole.points[at]);
      ASSERT_EQ(chunk.normals[i], whole.normals[at]);
    }
    ++chunks;
  });
  EXPECT_EQ(at, whole.points.size());
  EXPECT_GT(chunks, 3u);
}

}  // namespace
}  // namespace armap::sim
