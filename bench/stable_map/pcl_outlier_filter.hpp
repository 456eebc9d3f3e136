// PCL's statistical outlier removal (pcl::StatisticalOutlierRemoval) on a fused map, the one place
// the stable-map bench uses PCL: beside the map's own outlier handling (the count threshold and the
// free-space evidence) to show whether it removes ghosts the fusion leaves.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

namespace armap::bench {

// True for the points PCL keeps: mean distance to the k nearest neighbours within the cloud's mean
// + std_mul standard deviations. Empty when the bench was built without PCL.
std::vector<bool> pcl_statistical_inliers(std::span<const Eigen::Vector3f> points, int k, double std_mul);
bool have_pcl();

}  // namespace armap::bench
