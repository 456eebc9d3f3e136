// Dense depth maps of the lens images, rendered from the mesh through each lens's fisheye model:
// for every pixel, the range along the pixel's ray from the lens's projection centre to the first
// triangle (RAY RANGE, not z-depth: the simulator's ground_truth/depth/ convention), in
// millimetres, 0 = no surface (outside the lens's field of view, nothing hit, or beyond 65.535 m).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "armap/mesh/mesh_raycaster.hpp"
#include "armap/types/kannala_brandt.hpp"
#include "armap/types/pose.hpp"

namespace armap::mesh {

struct DepthImage {
  int width = 0, height = 0;
  std::vector<std::uint16_t> mm;  // row-major, rows top to bottom
};

inline constexpr float kDepthMaxM = 65.535f;  // the largest range a 16-bit millimetre pixel holds

// Every pixel's unit ray in the lens's optical frame (NaN outside the field of view), worked out
// once per lens and image size: the fisheye unprojection is two thirds of a depth map's time
// (bench/mesh/depth_map_bench), and every capture of a lens shares it. 12 bytes a pixel.
class LensRays {
 public:
  // MeshError for a non-positive size.
  LensRays(const FisheyeModel& lens, int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  std::span<const Eigen::Vector3f> row(int v) const {
    return {rays_.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(width_), static_cast<std::size_t>(width_)};
  }

 private:
  int width_, height_;
  std::vector<Eigen::Vector3f> rays_;
};

// T_world_lens: the lens's optical frame (z forward, x right, y down) in the mesh's frame.
// MeshError for a non-positive size.
DepthImage render_depth(const MeshRayCaster& caster, const FisheyeModel& lens, int width, int height,
                        const Pose3d& T_world_lens);
// The same from a lens's rays worked out before.
DepthImage render_depth(const MeshRayCaster& caster, const LensRays& rays, const Pose3d& T_world_lens);

}  // namespace armap::mesh
