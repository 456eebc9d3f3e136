#include <cstdint>
#include <limits>
#include <vector>

#include "armap/gicp/kd_tree.hpp"
#include "armap/mesh/poisson_mesh.hpp"

namespace armap::mesh {

std::size_t drop_vertices(TriangleMesh& mesh, const std::vector<char>& drop) {
  if (drop.size() != mesh.vertices.size()) throw MeshError("drop_vertices: one flag per vertex expected");
  // Triangles first (a triangle goes with any of its corners), then the vertices none uses.
  std::size_t kept_triangles = 0;
  for (const auto& t : mesh.triangles) {
    if (drop[t[0]] || drop[t[1]] || drop[t[2]]) continue;
    mesh.triangles[kept_triangles++] = t;
  }
  const std::size_t dropped = mesh.triangles.size() - kept_triangles;
  mesh.triangles.resize(kept_triangles);
  std::vector<char> used(mesh.vertices.size());
  for (const auto& t : mesh.triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
  constexpr std::uint32_t kGone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> renumber(mesh.vertices.size(), kGone);
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!used[i]) continue;
    renumber[i] = next;
    mesh.vertices[next] = mesh.vertices[i];
    if (!mesh.normals.empty()) mesh.normals[next] = mesh.normals[i];
    ++next;
  }
  mesh.vertices.resize(next);
  if (!mesh.normals.empty()) mesh.normals.resize(next);
  for (auto& t : mesh.triangles) {
    for (std::uint32_t& v : t) v = renumber[v];
  }
  return dropped;
}

std::size_t trim_far_from(TriangleMesh& mesh, std::span<const Eigen::Vector3f> points, double max_distance_m) {
  const gicp::KdTree tree(points);
  const auto max_sq = static_cast<float>(max_distance_m * max_distance_m);
  std::vector<char> far(mesh.vertices.size());
  std::int32_t hint = -1;  // Poisson's vertices come out in octree order: the last answer is near the next
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const gicp::Neighbour nb = tree.nearest(mesh.vertices[i], max_sq, hint);
    far[i] = nb.index < 0;
    if (nb.index >= 0) hint = nb.index;
  }
  return drop_vertices(mesh, far);
}

}  // namespace armap::mesh
