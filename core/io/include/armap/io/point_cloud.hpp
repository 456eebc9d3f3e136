// The point cloud that PLY and PCD files are read into and written from.
//
// Structure of arrays: an empty vector means the field is absent; a present field has one entry
// per point. Readers keep points as stored (NaN points of organised clouds included).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace armap::io {

struct PointCloud {
  std::vector<Eigen::Vector3f> points;   // m
  std::vector<Eigen::Vector3f> normals;  // unit vectors
  std::vector<float> intensity;          // sensor units, as stored
  std::vector<std::uint16_t> ring;       // laser index
  std::vector<double> time_s;            // s (absolute or relative, as the producer chose)

  std::size_t size() const { return points.size(); }
};

// Empty when every present field has points.size() entries; otherwise what is wrong
// ("9 intensity values for 10 points"). The writers refuse inconsistent clouds with this text.
std::string point_cloud_problem(const PointCloud& cloud);

}  // namespace armap::io
