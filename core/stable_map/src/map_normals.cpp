#include "armap/stable_map/map_normals.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "armap/stable_map/voxel_index.hpp"
#include "point_buckets.hpp"

namespace armap::stable_map {

std::vector<Eigen::Vector3f> estimate_normals(std::span<const MapPoint> map, const NormalParams& params, const RangeRunner& run) {
  if (!(params.radius_m > 0.0 && params.radius_m <= 10.0)) {
    throw std::invalid_argument("NormalParams.radius_m: expected (0, 10] m");
  }
  if (params.min_neighbours < 3) throw std::invalid_argument("NormalParams.min_neighbours: expected >= 3");
  // Points bucketed on a grid of radius-sized cells: the 27 cells around a point hold every
  // neighbour within the radius.
  const auto inv_cell = static_cast<float>(1.0 / params.radius_m);
  std::vector<Eigen::Vector3i> cells(map.size(), Eigen::Vector3i::Zero());
  std::vector<char> usable(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    usable[i] = acceptable_point(map[i].p);
    if (usable[i]) cells[i] = cell_of(map[i].p, inv_cell);
  }
  const PointBuckets buckets(cells, usable);
  const auto r2 = static_cast<float>(params.radius_m * params.radius_m);
  std::vector<Eigen::Vector3f> normals(map.size(), Eigen::Vector3f::Zero());
  // Each normal is independent of the others: ranges of points may go to the caller's threads.
  const auto estimate = [&](std::size_t first, std::size_t end) {
    for (std::size_t i = first; i < end; ++i) {
      const Eigen::Vector3f& q = map[i].p;
      if (!acceptable_point(q)) continue;
      const Eigen::Vector3i& c = cells[i];
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
      std::size_t n = 0;
      buckets.for_each_in(c - Eigen::Vector3i::Ones(), c + Eigen::Vector3i::Ones(), [&](std::uint32_t k) {
        const Eigen::Vector3f& p = map[k].p;
        if ((p - q).squaredNorm() > r2) return;
        const Eigen::Vector3d d = (p - q).cast<double>();  // about q: no cancellation far from the origin
        sum += d;
        outer += d * d.transpose();
        ++n;
      });
      if (n < params.min_neighbours) continue;
      const Eigen::Vector3d mean = sum / static_cast<double>(n);
      const Eigen::Matrix3d cov = outer / static_cast<double>(n) - mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(cov);
      // Collinear neighbours (an edge, a thin pole) leave the plane undefined.
      if (!(eig.eigenvalues()(1) > 1e-3 * eig.eigenvalues()(2))) continue;
      Eigen::Vector3f nrm = eig.eigenvectors().col(0).cast<float>().normalized();
      if (nrm.dot(map[i].view) < 0.0f) nrm = -nrm;
      normals[i] = nrm;
    }
  };
  if (run) {
    run(map.size(), estimate);
  } else {
    estimate(0, map.size());
  }
  return normals;
}

}  // namespace armap::stable_map
