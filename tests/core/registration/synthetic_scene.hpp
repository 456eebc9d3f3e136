// Synthetic feature scenes for the registration tests and benchmarks: surfaces sampled on a regular
// grid (planar features) and straight edges sampled along their length (edge features), in the map
// frame, plus a sensor model that returns the features within a range of a pose.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "armap/types/pose.hpp"

namespace armap::registration::testing {

struct FeatureScene {
  std::vector<Eigen::Vector3f> edges_map;
  std::vector<Eigen::Vector3f> planars_map;
};

// A 12 x 8 x 3 m room (floor at z = 0) with a 1.5 x 1 x 1.2 m box standing on the floor and a
// 0.6 x 0.6 x 2 m pillar: every direction is constrained. spacing_m: grid of the surfaces (edges are
// sampled at half of it); phase in [0, 1): grid offset as a fraction of the spacing, so a scan can be
// sampled from other places on the same surfaces than the map.
FeatureScene make_room_with_box(double spacing_m, double phase = 0.0);

// A corridor along x: walls at y = +-1 m, floor z = 0, ceiling z = 2.5 m, from x = -length/2 to
// +length/2, no end walls and no edges. Translation along x is unobservable.
FeatureScene make_corridor(double length_m, double spacing_m, double phase = 0.0);

// A row of furnished rooms along x (one every 14 m) for long walks.
FeatureScene make_long_building(double length_m, double spacing_m, double phase = 0.0);

// The features of `scene` within range_m of the base origin at T_map_base, expressed in base, with
// optional isotropic Gaussian noise (sigma_m) and deterministic sub-sampling (keep every stride-th).
FeatureScene observe(const FeatureScene& scene, const Pose3d& T_map_base, double range_m, double noise_sigma_m,
                     int stride, std::uint32_t seed);

// Replaces `fraction` of the points by uniform random points within a box of half-size extent_m
// around the base origin (outliers that match nothing or the wrong surface).
void add_outliers(std::vector<Eigen::Vector3f>& points, double fraction, double extent_m, std::uint32_t seed);

}  // namespace armap::registration::testing
