// The 360 camera of a simulated session: at each capture, every lens that fired is rendered at its
// true pose at the shutter instant (T_world_base(t) * the true rig's T_base_cam), written as
// camera/<capture id>/lens<k>.jpg, with its true range per pixel as
// ground_truth/depth/<capture id>/lens<k>.png, and its pose kept for ground_truth/lens_poses.json.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/sim/camera/lens_renderer.hpp"
#include "armap/sim/camera/lens_rays.hpp"
#include "armap/sim/camera/scene_shader.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/types/capture_event.hpp"
#include "armap/types/pose.hpp"
#include "armap/types/range_runner.hpp"

namespace armap::sim {

inline constexpr int kLensJpegQuality = 90;
inline constexpr int kDepthZlibLevel = 1;  // depth maps compress 2-3x at any level; level 1 is 3x faster than 6

// One lens image as written: where its files are and the pose and model it was rendered with.
struct LensShotRecord {
  std::uint32_t capture_id = 0;
  TstUs tst_us = 0;
  int lens = 0;
  config::LensConfig model;  // the lens as rendered: id, size and intrinsics at the image scale
  Pose3d T_map_lens;         // the true pose, in the frame of ground_truth/trajectory.tum
  std::string image, depth;  // bundle-relative paths
};

class CaptureCamera {
 public:
  // `true_camera`: the camera of the session's true rig (lens mounts with their mounting error).
  // std::invalid_argument for an image scale outside (0, 1].
  CaptureCamera(const RayCaster& caster, const SceneShader& shader, const config::CameraConfig& true_camera,
                double image_scale, std::string bundle_dir, RangeRunner runner);

  // Renders and writes every lens of the capture's mask that the rig has; fills capture.files
  // (lens order) and sets its status: ok, lens_failed when the rig lacks a lens the mask names,
  // no_images when it has none of them. T_world_base: the base's true pose at the shutter,
  // t_s its simulation time, exposure the capture's light level. Throws io::IoError when a file
  // cannot be written.
  void shoot(CaptureEvent& capture, const Pose3d& T_world_base, double t_s, double exposure, const Pose3d& T_map_world);

  const std::vector<LensShotRecord>& shots() const { return shots_; }
  std::uint64_t jpeg_bytes() const { return jpeg_bytes_; }
  std::uint64_t depth_bytes() const { return depth_bytes_; }

 private:
  const LensRays& rays_for(const config::LensConfig& lens);

  const RayCaster& caster_;
  const SceneShader& shader_;
  std::vector<config::LensConfig> lenses_;  // scaled
  std::string dir_;
  RangeRunner runner_;
  // One ray table per distinct lens model (the four lenses of the nominal rig share one).
  std::vector<std::pair<config::LensConfig, std::unique_ptr<LensRays>>> tables_;
  LensImage image_;  // reused lens after lens
  std::vector<LensShotRecord> shots_;
  std::uint64_t jpeg_bytes_ = 0, depth_bytes_ = 0;
};

// ground_truth/lens_poses.json (docs/file-formats.md): every lens image's true pose and model.
std::string lens_poses_json(const std::vector<LensShotRecord>& shots, double image_scale);

}  // namespace armap::sim
