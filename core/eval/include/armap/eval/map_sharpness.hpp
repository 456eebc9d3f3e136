// How sharp an accumulated point cloud is (the de-skewed scans moved by their estimated poses):
// for each query point, a plane is fitted to the map points within radius_m of it and the
// point's distance to that plane is its residual. A well-registered map of planar surfaces has
// residuals at the range-noise level (a Gaussian sigma gives a mean of sigma * sqrt(2/pi)); a
// trajectory error doubles walls and corners and thickens every surface, raising the figures.
// Needs no ground truth, which is why it is the figure for real captures.
//
// A neighbourhood counts as a plane only when it spans two directions: the standard deviation
// along its middle principal axis is at least min_spread_fraction * radius_m. Without that, the
// points of a single far ring (a line) fit any plane through it with residual 0 and a sparse map
// would look perfectly sharp. Points whose neighbourhood is a line or has fewer than
// min_neighbours points get no residual; planes() says how many had one.
//
// Cost is bounded for dense maps (a static sensor stacks 40 copies of each surface): queries are
// every stride-th point (stride = ceil(points / max_queries)), and the neighbours of a query are
// taken with a step chosen from the cell populations so that about max_candidates points are
// examined. Points are bucketed in a cubic grid of cell radius_m, stably sorted by cell, so
// within a cell the step picks evenly across scans and positions; the result depends only on
// the input order and the parameters.
#pragma once

#include <cstddef>
#include <span>

#include <Eigen/Core>

namespace armap::eval {

struct SharpnessParams {
  double radius_m = 0.15;            // neighbour sphere: a few ring spacings of an RS-16 at 2-4 m
  int min_neighbours = 8;            // a plane from fewer is mostly its own noise
  double min_spread_fraction = 0.2;  // a disc of radius r has r/2 along each in-plane axis
  std::size_t max_queries = 200'000;
  std::size_t max_candidates = 4096;  // points examined per query (step over the 27 cells)
};

struct SharpnessResult {
  std::size_t points = 0;                                 // finite input points
  std::size_t queries = 0;                                // points a residual was attempted for
  std::size_t planes = 0;                                 // queries whose neighbourhood was a plane (have a residual)
  double mean_m = 0, median_m = 0, p90_m = 0, rms_m = 0;  // of |point-to-plane distance| (0 if no plane)
};

// std::invalid_argument for a non-positive or non-finite radius, min_neighbours < 3, a spread
// fraction outside [0, 1), max_queries or max_candidates of 0. Non-finite points are ignored.
SharpnessResult map_sharpness(std::span<const Eigen::Vector3f> points, const SharpnessParams& params = {});

}  // namespace armap::eval
