#include "armap/mesh/depth_map.hpp"

#include <cmath>
#include <string>

namespace armap::mesh {

LensRays::LensRays(const FisheyeModel& lens, int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw MeshError("depth map: image size " + std::to_string(width) + " x " + std::to_string(height));
  }
  rays_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  const float nan = std::nanf("");
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::optional<Eigen::Vector3d> ray = lens.unproject(Eigen::Vector2d(u, v));
      rays_[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)] =
          ray ? Eigen::Vector3f(ray->cast<float>()) : Eigen::Vector3f::Constant(nan);
    }
  }
}

DepthImage render_depth(const MeshRayCaster& caster, const LensRays& rays, const Pose3d& T_world_lens) {
  const int width = rays.width(), height = rays.height();
  DepthImage out{width, height, std::vector<std::uint16_t>(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0)};
  const Eigen::Matrix3f R = T_world_lens.rotation().toRotationMatrix().cast<float>();
  const Eigen::Vector3f origin = T_world_lens.translation().cast<float>();
  // A row at a time: its rays are one origin and neighbouring directions, 16 to an Embree packet.
  std::vector<Eigen::Vector3f> dirs(static_cast<std::size_t>(width));
  std::vector<float> range(static_cast<std::size_t>(width));
  for (int v = 0; v < height; ++v) {
    const std::span<const Eigen::Vector3f> row_rays = rays.row(v);
    for (int u = 0; u < width; ++u) dirs[static_cast<std::size_t>(u)] = R * row_rays[static_cast<std::size_t>(u)];  // NaN stays NaN
    caster.ranges(origin, dirs, kDepthMaxM, range);
    std::uint16_t* row = out.mm.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(width);
    for (int u = 0; u < width; ++u) {
      const float r = range[static_cast<std::size_t>(u)];
      const long mm = std::lround(static_cast<double>(r) * 1000.0);
      row[u] = r > 0.0f && mm <= 65535 ? static_cast<std::uint16_t>(mm) : std::uint16_t{0};
    }
  }
  return out;
}

DepthImage render_depth(const MeshRayCaster& caster, const FisheyeModel& lens, int width, int height,
                        const Pose3d& T_world_lens) {
  return render_depth(caster, LensRays(lens, width, height), T_world_lens);
}

}  // namespace armap::mesh
