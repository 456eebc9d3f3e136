// Samples the static scene's visible surfaces on a regular grid per triangle, for
// ground_truth/map.ply ("what a survey-grade scanner would give").
#pragma once

#include <vector>

#include <Eigen/Core>

#include "armap/sim/scene.hpp"

namespace armap::sim {

struct SurfaceSamples {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;
};

// Every visible triangle sampled so that no point of it is farther than spacing_m from a sample
// along the surface (spacing_m = 0.02 for the bundle). People are never included.
SurfaceSamples sample_surfaces(const Scene& scene, double spacing_m);

}  // namespace armap::sim
