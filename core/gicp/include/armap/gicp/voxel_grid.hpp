// Voxel-grid downsampling: one point per occupied voxel, the centroid of the points in it.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

namespace armap::gicp {

// Centroids (summed in double) of the usable points (kd_tree.hpp: finite, |coordinate| < 1e6 m) in
// each voxel of edge voxel_size_m (in [0.001, 100] m, else std::invalid_argument), voxels aligned
// with the origin. Output in voxel order (x index, then y, then z), so it does not depend on the
// input's order beyond the rounding of the sums.
std::vector<Eigen::Vector3f> voxel_downsample(std::span<const Eigen::Vector3f> points, double voxel_size_m);

}  // namespace armap::gicp
