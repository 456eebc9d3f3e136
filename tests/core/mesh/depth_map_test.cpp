// Rays against the mesh and the lens's depth map (mesh_raycaster.hpp, depth_map.hpp): a wall 3 m
// in front of a lens gives the analytic ray range at the centre pixel and off the axis, nothing
// outside the field of view or behind; mesh.ply written and read back.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armap/io/ply.hpp"
#include "armap/mesh/depth_map.hpp"

namespace armap::mesh {
namespace {

using V = Eigen::Vector3f;

// A 40 m x 40 m wall in the plane x = 3 (map frame), as two triangles.
TriangleMesh wall_at_x3() {
  TriangleMesh m;
  m.vertices = {V(3, -20, -20), V(3, 20, -20), V(3, 20, 20), V(3, -20, 20)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(MeshRayCaster, RangesAlongRays) {
  const MeshRayCaster caster(wall_at_x3());
  EXPECT_EQ(caster.triangles(), 2u);
  const std::vector<V> dirs = {V(1, 0, 0), V(1, 1, 0).normalized(), V(-1, 0, 0), V(std::nanf(""), 0, 0), V(0, 0, 1)};
  std::vector<float> range(dirs.size());
  caster.ranges(V(0, 0, 0), dirs, 100.0f, range);
  EXPECT_NEAR(range[0], 3.0f, 1e-5f);
  EXPECT_NEAR(range[1], 3.0f * std::sqrt(2.0f), 1e-5f);
  EXPECT_EQ(range[2], 0.0f);  // behind
  EXPECT_EQ(range[3], 0.0f);  // not a direction
  EXPECT_EQ(range[4], 0.0f);  // along the wall
  caster.ranges(V(0, 0, 0), std::span<const V>(dirs).first(1), 2.5f, std::span<float>(range).first(1));
  EXPECT_EQ(range[0], 0.0f);  // beyond the range asked
  std::vector<float> wrong(1);
  EXPECT_THROW(caster.ranges(V(0, 0, 0), dirs, 10.0f, wrong), MeshError);
  TriangleMesh bad = wall_at_x3();
  bad.triangles.push_back({0, 1, 9});
  EXPECT_THROW(MeshRayCaster{bad}, MeshError);
}

TEST(DepthMap, AWallInFrontOfALens) {
  const MeshRayCaster caster(wall_at_x3());
  const KannalaBrandt k{93.0, 93.0, 115.0, 192.0, 0.02, -0.01, 0.003, -0.0005};  // rig.md's lens at a tenth
  const FisheyeModel lens(k);
  // The lens looks along +x: optical z = map x, optical x = map -y, optical y = map -z.
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Pose3d T_world_lens(R, Eigen::Vector3d(0, 0, 0));
  const DepthImage d = render_depth(caster, lens, 231, 384, T_world_lens);
  ASSERT_EQ(d.mm.size(), 231u * 384u);
  const auto at = [&](int u, int v) { return d.mm[static_cast<std::size_t>(v) * 231u + static_cast<std::size_t>(u)]; };
  EXPECT_EQ(at(115, 192), 3000);
  // 60 px right of centre: theta_d = 60 / 93, theta from the model; range = 3 / cos(theta).
  const auto ray = lens.unproject(Eigen::Vector2d(175, 192));
  ASSERT_TRUE(ray);
  EXPECT_NEAR(at(175, 192), 3000.0 / ray->z(), 1.0);
  // 185 px below centre: theta_d 1.99 rad, more than 90 deg off the axis: behind the lens, no wall.
  EXPECT_EQ(at(115, 377), 0);
  EXPECT_THROW(render_depth(caster, lens, 0, 10, T_world_lens), MeshError);
}

TEST(MeshPly, WrittenAndReadBack) {
  TriangleMesh m = wall_at_x3();
  m.normals.assign(4, V(-1, 0, 0));
  const std::string path = (std::filesystem::temp_directory_path() / "armap_mesh_ply_test.ply").string();
  write_mesh_ply(path, m);
  const io::PointCloud c = io::read_ply(path);  // the vertices (the point reader skips the faces)
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_EQ(c.points[2], V(3, 20, 20));
  ASSERT_EQ(c.normals.size(), 4u);
  std::string bytes(std::filesystem::file_size(path), '\0');
  std::ifstream(path, std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const std::size_t body = bytes.find("end_header\n") + 11;
  EXPECT_NE(bytes.find("element face 2\nproperty list uchar int vertex_indices\n"), std::string::npos);
  EXPECT_EQ(bytes.size() - body, 4u * 24u + 2u * 13u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[body + 96]), 3u);  // the first face's count
  m.normals.pop_back();
  EXPECT_THROW(write_mesh_ply(path, m), MeshError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace armap::mesh
