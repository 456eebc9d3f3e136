// The Poisson mesh (poisson_mesh.hpp): a closed room with an open door (its six faces sampled
// but for the doorway) gives a mesh whose vertices lie on the room, and the trims take away the
// skin Poisson's watertight surface closes over the doorway; too few points or no normals are a MeshError; the trims alone on small meshes.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "armap/mesh/poisson_mesh.hpp"

namespace armap::mesh {
namespace {

using V = Eigen::Vector3f;

// The doorway in the x = 0 wall: y 0.6..1.4, z 0.4..1.6.
bool in_doorway(float y, float z) { return y > 0.6f && y < 1.4f && z > 0.4f && z < 1.6f; }

// A 2 m room's six faces sampled every 2 cm with normals facing in (the walk is inside), but for
// the doorway.
void open_box(std::vector<V>& points, std::vector<V>& normals) {
  for (float a = 0.01f; a < 2.0f; a += 0.02f) {
    for (float b = 0.01f; b < 2.0f; b += 0.02f) {
      points.emplace_back(a, b, 0.0f), normals.emplace_back(0.0f, 0.0f, 1.0f);
      points.emplace_back(a, b, 2.0f), normals.emplace_back(0.0f, 0.0f, -1.0f);
      if (!in_doorway(a, b)) points.emplace_back(0.0f, a, b), normals.emplace_back(1.0f, 0.0f, 0.0f);
      points.emplace_back(2.0f, a, b), normals.emplace_back(-1.0f, 0.0f, 0.0f);
      points.emplace_back(a, 0.0f, b), normals.emplace_back(0.0f, 1.0f, 0.0f);
      points.emplace_back(a, 2.0f, b), normals.emplace_back(0.0f, -1.0f, 0.0f);
    }
  }
  // The corridor outside the doorway (x -1.5..0, its floor), so that the doorway lies inside the
  // solver's domain and not on its border.
  for (float a = -1.49f; a < 0.0f; a += 0.02f) {
    for (float b = 0.01f; b < 2.0f; b += 0.02f) points.emplace_back(a, b, 0.0f), normals.emplace_back(0.0f, 0.0f, 1.0f);
  }
}

float distance_to_box_faces(const V& p) {  // to the sampled surface (the doorway's edge included)
  const auto clamp01 = [](float x) { return std::clamp(x, 0.0f, 2.0f); };
  const V c(clamp01(p.x()), clamp01(p.y()), clamp01(p.z()));
  V wall(0.0f, c.y(), c.z());
  if (in_doorway(c.y(), c.z())) {  // the nearest point of the wall is on the doorway's edge
    const float dy = std::min(c.y() - 0.6f, 1.4f - c.y()), dz = std::min(c.z() - 0.4f, 1.6f - c.z());
    if (dy < dz) wall.y() = c.y() - 0.6f < 1.4f - c.y() ? 0.6f : 1.4f;
    else wall.z() = c.z() - 0.4f < 1.6f - c.z() ? 0.4f : 1.6f;
  }
  float best = (p - wall).norm();
  if (p.x() < 0.0f) best = std::min(best, V(0.0f, p.y() - c.y(), p.z()).norm());  // the corridor's floor
  for (const V& q : {V(c.x(), c.y(), 0.0f), V(c.x(), c.y(), 2.0f), V(2.0f, c.y(), c.z()), V(c.x(), 0.0f, c.z()), V(c.x(), 2.0f, c.z())}) {
    best = std::min(best, (p - q).norm());
  }
  return best;
}

TEST(PoissonMesh, AnOpenBoxGetsNoLid) {
  std::vector<V> points, normals;
  open_box(points, normals);
  PoissonParams p;
  p.depth = 6;  // 2.2 m / 64: 3.4 cm cells
  PoissonReport r;
  const TriangleMesh mesh = poisson_mesh(points, normals, p, &r);
  EXPECT_EQ(r.depth, 6);
  EXPECT_EQ(r.points, points.size());
  EXPECT_GT(r.triangles_solved, mesh.triangles.size());
  EXPECT_GT(r.triangles_low_density + r.triangles_far, 0u);  // the skin Poisson closed over the doorway
  ASSERT_GT(mesh.triangles.size(), 5'000u);
  EXPECT_TRUE(mesh_problem(mesh).empty());
  ASSERT_EQ(mesh.normals.size(), mesh.vertices.size());
  double sum = 0.0;
  float worst = 0.0f;
  std::size_t skin = 0;
  for (const V& v : mesh.vertices) {
    const float d = distance_to_box_faces(v);
    sum += static_cast<double>(d);
    worst = std::max(worst, d);
    skin += std::abs(v.x()) < 0.3f && v.y() > 0.8f && v.y() < 1.2f && v.z() > 0.6f && v.z() < 1.4f;
  }
  EXPECT_LT(sum / static_cast<double>(mesh.vertices.size()), 0.005);  // mean within 5 mm of the box
  EXPECT_LT(worst, static_cast<float>(p.max_distance_m) + 0.01f);
  EXPECT_EQ(skin, 0u);  // nothing in the doorway more than 0.2 m from its edge
  // Without the trims, the skin is there; the distance trim alone also takes it away.
  p.max_distance_m = 0.0;
  p.density_quantile = 0.0;
  const TriangleMesh closed = poisson_mesh(points, normals, p);
  std::size_t closed_skin = 0;
  for (const V& v : closed.vertices) closed_skin += std::abs(v.x()) < 0.3f && v.y() > 0.8f && v.y() < 1.2f && v.z() > 0.6f && v.z() < 1.4f;
  EXPECT_GT(closed_skin, 10u);
  p.max_distance_m = 0.1;
  const TriangleMesh trimmed = poisson_mesh(points, normals, p, &r);
  EXPECT_GT(r.triangles_far, 0u);
  for (const V& v : trimmed.vertices) EXPECT_LT(distance_to_box_faces(v), 0.11f);
}

TEST(PoissonMesh, TooLittleToMeshIsAClearError) {
  std::vector<V> points(50, V(1.0f, 2.0f, 3.0f)), normals(50, V(0.0f, 0.0f, 1.0f));
  EXPECT_THROW(poisson_mesh(points, normals), MeshError);
  std::vector<V> box, box_normals;
  open_box(box, box_normals);
  box_normals.pop_back();
  try {
    poisson_mesh(box, box_normals);
    FAIL() << "no throw";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("one normal per point"), std::string::npos) << e.what();
  }
  std::vector<V> zero(box.size(), V::Zero());  // points without a normal (map.ply writes zeros) do not vote
  EXPECT_THROW(poisson_mesh(box, zero), MeshError);
}

TEST(PoissonMesh, DepthFollowsTheExtent) {
  PoissonParams p;
  EXPECT_EQ(poisson_depth_for(2.0, p), 6);     // 2 m / 64 = 3.1 cm <= 6 cm
  EXPECT_EQ(poisson_depth_for(40.0, p), 10);   // 40 m / 1024 = 3.9 cm
  EXPECT_EQ(poisson_depth_for(100.0, p), 10);  // capped: 9.8 cm cells on a 100 m campus
  p.depth = 8;
  EXPECT_EQ(poisson_depth_for(100.0, p), 8);
}

TEST(MeshTrim, DropsTrianglesWithAFarCornerAndTheirLoneVertices) {
  TriangleMesh m;
  m.vertices = {V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), V(5, 5, 0), V(9, 9, 9)};
  m.normals.assign(m.vertices.size(), V(0, 0, 1));
  m.triangles = {{0, 1, 2}, {1, 2, 3}};
  const std::vector<V> seen = {V(0, 0, 0.01f), V(1, 0, 0.02f), V(0, 1, 0)};
  EXPECT_EQ(trim_far_from(m, seen, 0.1), 1u);
  ASSERT_EQ(m.triangles.size(), 1u);
  ASSERT_EQ(m.vertices.size(), 3u);  // (5, 5, 0) went with its triangle, (9, 9, 9) had none
  EXPECT_EQ(m.normals.size(), 3u);
  EXPECT_TRUE(mesh_problem(m).empty());
  std::vector<char> wrong(2);
  EXPECT_THROW(drop_vertices(m, wrong), MeshError);
  m.triangles.push_back({0, 1, 7});
  EXPECT_NE(mesh_problem(m).find("vertex 7"), std::string::npos);
}

}  // namespace
}  // namespace armap::mesh
