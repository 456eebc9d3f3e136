#include "armap/stable_map/map_normals.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "armap/stable_map/voxel_index.hpp"

namespace armap::stable_map {

std::vector<Eigen::Vector3f> estimate_normals(std::span<const MapPoint> map, const NormalParams& params, const RangeRunner& run) {
  if (!(params.radius_m > 0.0 && params.radius_m <= 10.0)) {
    throw std::invalid_argument("NormalParams.radius_m: expected (0, 10] m");
  }
  if (params.min_neighbours < 3) throw std::invalid_argument("NormalParams.min_neighbours: expected >= 3");
  // Points bucketed on a grid of radius-sized cells: the 27 cells around a point hold every
  // neighbour within the radius.
  const auto inv_cell = static_cast<float>(1.0 / params.radius_m);
  std::vector<std::pair<VoxelKey, std::uint32_t>> keyed;
  keyed.reserve(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (acceptable_point(map[i].p)) keyed.emplace_back(key_of(cell_of(map[i].p, inv_cell)), static_cast<std::uint32_t>(i));
  }
  std::sort(keyed.begin(), keyed.end());
  VoxelIndex cells;
  std::vector<std::uint32_t> begin;
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      cells.insert(keyed[i].first, static_cast<std::uint32_t>(begin.size()));
      begin.push_back(static_cast<std::uint32_t>(i));
    }
  }
  begin.push_back(static_cast<std::uint32_t>(keyed.size()));
  const auto r2 = static_cast<float>(params.radius_m * params.radius_m);
  std::vector<Eigen::Vector3f> normals(map.size(), Eigen::Vector3f::Zero());
  // Each normal is independent of the others: ranges of points may go to the caller's threads.
  const auto estimate = [&](std::size_t first, std::size_t end) {
  for (std::size_t i = first; i < end; ++i) {
    const Eigen::Vector3f& q = map[i].p;
    if (!acceptable_point(q)) continue;
    const Eigen::Vector3i c = cell_of(q, inv_cell);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    std::size_t n = 0;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint32_t cell = cells.find(pack_key(c.x() + dx, c.y() + dy, c.z() + dz));
          if (cell == kNoIndex) continue;
          for (std::uint32_t k = begin[cell]; k < begin[cell + 1]; ++k) {
            const Eigen::Vector3f& p = map[keyed[k].second].p;
            if ((p - q).squaredNorm() > r2) continue;
            const Eigen::Vector3d d = (p - q).cast<double>();  // about q: no cancellation far from the origin
            sum += d;
            outer += d * d.transpose();
            ++n;
          }
        }
      }
    }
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
