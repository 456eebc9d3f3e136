// Rays against a triangle mesh (Embree 3, one thread): the first hit's range along a ray, for the
// depth maps of the lens images. Embree stays inside mesh_raycaster.cpp.
#pragma once

#include <cstddef>
#include <memory>
#include <span>

#include <Eigen/Core>

#include "armap/mesh/triangle_mesh.hpp"

namespace armap::mesh {

class MeshRayCaster {
 public:
  // Builds the acceleration structure; MeshError for an inconsistent mesh or an Embree failure.
  explicit MeshRayCaster(const TriangleMesh& mesh);
  ~MeshRayCaster();
  MeshRayCaster(const MeshRayCaster&) = delete;
  MeshRayCaster& operator=(const MeshRayCaster&) = delete;

  // Rays from one origin along unit directions (up to 16 at a time are one Embree packet):
  // range[i] = distance to the first triangle along dirs[i], or 0 when nothing is hit within
  // max_range_m (or the direction is not finite). range.size() == dirs.size().
  void ranges(const Eigen::Vector3f& origin, std::span<const Eigen::Vector3f> dirs, float max_range_m,
              std::span<float> range) const;

  std::size_t triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace armap::mesh
