// Which points of the world lie on an edge (two surfaces meeting) or on one plane, from the
// simulator's ground-truth map (ground_truth/map.ply: surface samples with their normals).
//
// A query point is looked up in a voxel hash (voxel = radius, 27 voxels searched). Among the
// ground-truth samples within the radius: none -> kNone (free space, a person, a far outlier);
// two normals more than edge_angle_rad apart -> kEdge (the angle between the normals of the two
// surfaces, unsigned: the map's normals follow the mesh winding, and the two faces of a thin wall
// are one plane for this purpose; the diameter of the normal set is approximated by two farthest-point passes, within a
// factor 2 of the true one); otherwise kPlanar.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace armap::features {

enum class SurfaceKind : std::uint8_t { kNone, kPlanar, kEdge };

struct SurfaceTruthParams {
  // 2.5 x the 0.05 m map spacing (a sample is always within reach) + 3 sigma of 1 cm range noise.
  double radius_m = 0.155;
  double edge_angle_rad = 30.0 * 0.017453292519943295;
};

class SurfaceTruth {
 public:
  // std::invalid_argument if the sizes differ, the radius is not positive or a coordinate is so
  // large the voxel index overflows 21 bits.
  SurfaceTruth(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
               const SurfaceTruthParams& params = {});

  SurfaceKind classify(const Eigen::Vector3d& p_world) const;
  std::size_t size() const { return points_.size(); }

 private:
  std::uint64_t key_of(std::int64_t ix, std::int64_t iy, std::int64_t iz) const;

  SurfaceTruthParams params_;
  double inv_voxel_ = 0.0;
  float cos_edge_ = 0.0f;
  std::vector<Eigen::Vector3f> points_, normals_;  // sorted by voxel
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;
};

}  // namespace armap::features
