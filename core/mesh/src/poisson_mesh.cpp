// The one translation unit that sees Open3D (its headers are heavy and its types stay here).
#include "armap/mesh/poisson_mesh.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>

namespace armap::mesh {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int poisson_depth_for(double extent_m, const PoissonParams& p) {
  if (p.depth > 0) return p.depth;
  int depth = 1;
  while (depth < p.max_depth && extent_m / std::ldexp(1.0, depth) > p.cell_m) ++depth;
  return depth;
}

TriangleMesh poisson_mesh(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> normals,
                          const PoissonParams& params, PoissonReport* report) {
  PoissonReport r;
  r.points = points.size();
  if (points.size() < params.min_points) {
    throw MeshError("Poisson needs at least " + std::to_string(params.min_points) + " points with normals; the map has " +
                    std::to_string(points.size()));
  }
  if (normals.size() != points.size()) {
    throw MeshError("Poisson needs one normal per point: " + std::to_string(normals.size()) + " normals for " +
                    std::to_string(points.size()) + " points");
  }
  open3d::geometry::PointCloud cloud;
  cloud.points_.reserve(points.size());
  cloud.normals_.reserve(points.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite() || !normals[i].allFinite() || normals[i].squaredNorm() < 0.5f) continue;  // no normal: no vote
    cloud.points_.push_back(points[i].cast<double>());
    cloud.normals_.push_back(normals[i].cast<double>());
    lo = lo.cwiseMin(cloud.points_.back());
    hi = hi.cwiseMax(cloud.points_.back());
  }
  if (cloud.points_.size() < params.min_points) {
    throw MeshError("Poisson needs at least " + std::to_string(params.min_points) + " points with normals; " +
                    std::to_string(cloud.points_.size()) + " of the map's " + std::to_string(points.size()) + " have one");
  }
  const double extent = (hi - lo).maxCoeff();
  r.depth = poisson_depth_for(extent, params);
  r.cell_m = extent / std::ldexp(1.0, r.depth);
  auto start = std::chrono::steady_clock::now();
  auto [solved, density] = open3d::geometry::TriangleMesh::CreateFromPointCloudPoisson(
      cloud, static_cast<std::size_t>(r.depth), 0.0f, 1.1f, params.linear_fit, params.threads);
  r.solve_s = seconds_since(start);
  if (!solved || solved->vertices_.empty() || solved->triangles_.empty()) throw MeshError("Poisson returned no surface");
  r.vertices_solved = solved->vertices_.size();
  r.triangles_solved = solved->triangles_.size();

  TriangleMesh mesh;
  mesh.vertices.reserve(solved->vertices_.size());
  for (const Eigen::Vector3d& v : solved->vertices_) mesh.vertices.push_back(v.cast<float>());
  if (solved->HasVertexNormals()) {
    for (const Eigen::Vector3d& n : solved->vertex_normals_) mesh.normals.push_back(n.cast<float>());
  }
  mesh.triangles.reserve(solved->triangles_.size());
  for (const Eigen::Vector3i& t : solved->triangles_) {
    mesh.triangles.push_back({static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]), static_cast<std::uint32_t>(t[2])});
  }
  solved.reset();

  start = std::chrono::steady_clock::now();
  if (params.density_quantile > 0.0 && density.size() == mesh.vertices.size()) {
    std::vector<double> sorted = density;
    const auto k = static_cast<std::size_t>(params.density_quantile * static_cast<double>(sorted.size() - 1));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
    const double cut = sorted[k];
    std::vector<char> drop(density.size());
    for (std::size_t i = 0; i < density.size(); ++i) drop[i] = density[i] < cut;
    r.triangles_low_density = drop_vertices(mesh, drop);
  }
  if (params.max_distance_m > 0.0) r.triangles_far = trim_far_from(mesh, points, params.max_distance_m);
  r.trim_s = seconds_since(start);
  if (report != nullptr) *report = r;
  return mesh;
}

}  // namespace armap::mesh
