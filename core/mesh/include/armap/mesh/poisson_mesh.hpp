// The map's surface as a triangle mesh (paper IV-E): screened Poisson reconstruction of the stable
// map's points and normals (Open3D's, from Debian; PCL's Poisson is the older solver, backend.md),
// then trimmed so that it invents no surface where the walk saw nothing: first the vertices of
// lowest Poisson density (the solver's own measure of how many points stood behind a surface),
// then every triangle with a corner farther than max_distance_m from every map point (the
// closed doors and the skins over unseen rooms that Poisson's watertight surface adds).
#pragma once

#include <cstddef>
#include <span>

#include <Eigen/Core>

#include "armap/mesh/triangle_mesh.hpp"

namespace armap::mesh {

struct PoissonParams {
  int depth = 0;                  // octree depth; 0: the smallest whose cell is at most cell_m over the map's extent
  double cell_m = 0.06;           // the finest cell wanted (depth 0): about the stable map's 5 cm voxel
  int max_depth = 10;             // time and memory grow ~4x a level (office, 180 s: depth 10 took 62 s of one core)
  double density_quantile = 0.02; // vertices below this quantile of density dropped (0: none)
  double max_distance_m = 0.10;   // a triangle corner farther than this from every map point drops the triangle (0: no trim)
  int threads = 1;                // the solver's threads (core/ stays single-threaded unless the caller asks)
  std::size_t min_points = 100;   // fewer points: MeshError, no mesh
  // Iso-vertices placed by linear interpolation of the implicit function along each edge, not at
  // the edge's middle (Open3D's linear_fit; docs/mapping.md "Depth maps" has the measurement).
  bool linear_fit = true;
};

struct PoissonReport {
  int depth = 0;
  double cell_m = 0.0;  // the map's largest extent / 2^depth
  std::size_t points = 0;
  std::size_t vertices_solved = 0, triangles_solved = 0;  // what the solver returned
  std::size_t triangles_low_density = 0;  // dropped with a low-density corner
  std::size_t triangles_far = 0;          // dropped with a corner far from the map
  double solve_s = 0.0, trim_s = 0.0;
};

// MeshError when there are fewer than min_points points, normals are missing or not one per point,
// or the solver returns nothing.
TriangleMesh poisson_mesh(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> normals,
                          const PoissonParams& params = {}, PoissonReport* report = nullptr);

// The depth poisson_mesh uses for points spanning `extent_m` (its largest side).
int poisson_depth_for(double extent_m, const PoissonParams& params);

// Drops the triangles with a corner farther than max_distance_m from every point, then the
// vertices no triangle uses (indices renumbered, order kept). Returns the triangles dropped.
std::size_t trim_far_from(TriangleMesh& mesh, std::span<const Eigen::Vector3f> points, double max_distance_m);

// Drops the vertices marked in `drop` (one flag per vertex) with the triangles that use them.
// Returns the triangles dropped.
std::size_t drop_vertices(TriangleMesh& mesh, const std::vector<char>& drop);

}  // namespace armap::mesh
