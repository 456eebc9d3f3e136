// The ray-cast visibility fallback: a lidar in a closed room sees its walls, not what is behind
// them, and nothing nearer than its minimum range.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "armap/eval/visible_surface.hpp"

namespace armap::eval {
namespace {

using V = Eigen::Vector3f;

// Two concentric square "rooms" (vertical walls of 2 m at x, y = +-h), sampled every 2 cm.
void add_square(std::vector<V>& out, float h) {
  for (float s = -h; s <= h; s += 0.02f) {
    for (float z = -1.0f; z <= 1.0f; z += 0.02f) {
      out.insert(out.end(), {V(s, -h, z), V(s, h, z), V(-h, s, z), V(h, s, z)});
    }
  }
}

TEST(RayCastVisible, TheInnerRoomHidesTheOuterOne) {
  std::vector<V> pts;
  add_square(pts, 3.0f);
  const std::size_t inner = pts.size();
  add_square(pts, 6.0f);
  LidarBeams lidar;
  for (int e = -15; e <= 15; e += 2) lidar.elevation_rad.push_back(e * 3.14159265 / 180);
  const std::vector<Pose3d> poses = {Pose3d::identity()};
  const std::vector<std::uint8_t> vis = ray_cast_visible(pts, poses, std::span(&lidar, 1));
  std::size_t seen_inner = 0, seen_outer = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) (i < inner ? seen_inner : seen_outer) += vis[i];
  EXPECT_GT(seen_inner, 100u);
  EXPECT_EQ(seen_outer, 0u);
  // Within the minimum range nothing is reported, and the wall still blocks the rays.
  lidar.min_range_m = 10.0;
  const std::vector<std::uint8_t> none = ray_cast_visible(pts, poses, std::span(&lidar, 1));
  EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);
}

TEST(RayCastVisible, RefusesBadParameters) {
  const std::vector<V> pts = {V(1, 0, 0)};
  const std::vector<Pose3d> poses = {Pose3d::identity()};
  EXPECT_THROW(ray_cast_visible(pts, poses, {}), std::invalid_argument);
  LidarBeams lidar;
  RayCastVisibilityParams p;
  p.voxel_m = 0;
  EXPECT_THROW(ray_cast_visible(pts, poses, std::span(&lidar, 1), p), std::invalid_argument);
}

}  // namespace
}  // namespace armap::eval
