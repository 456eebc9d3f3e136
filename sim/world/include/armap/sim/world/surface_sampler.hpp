// Samples the static scene's visible surfaces on a regular grid per triangle, for
// ground_truth/map.ply ("what a survey-grade scanner would give").
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "armap/sim/world/scene.hpp"

namespace armap::sim {

struct SurfaceSamples {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;
};

// Every visible triangle sampled so that no point of it is farther than spacing_m from a sample
// along the surface (spacing_m = 0.02 for the bundle). People are never included.
SurfaceSamples sample_surfaces(const Scene& scene, double spacing_m);

// The same samples in the same order, handed over in chunks of about chunk_points so a writer
// can stream them (the campus at 2 cm is ~38 M points, ~0.9 GB held at once).
void sample_surfaces_chunked(const Scene& scene, double spacing_m, std::size_t chunk_points,
                             const std::function<void(const SurfaceSamples& chunk)>& sink);
// How many samples sample_surfaces would return (for a PLY header before streaming).
std::size_t count_surface_samples(const Scene& scene, double spacing_m);
// The area of the faces sample_surfaces walks (before the per-sample visibility test), m^2: the
// sample count is about this / spacing^2, known without sampling.
double sampled_surface_area_m2(const Scene& scene);

}  // namespace armap::sim
