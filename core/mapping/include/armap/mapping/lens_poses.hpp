// The pose of every lens image of every capture (paper IV-E, the AR Map's "colour images with
// 6-DoF poses"): the trajectory interpolated on SE(3) at the capture's shutter instant (rotation
// slerp, translation linear between the two sweeps around it) and composed with the lens mount,
//   T_map_cam = T_map_base(t_shutter) * T_base_cam,
// with the camera frame of the rig file (optical: z forward, x right, y down). The trajectory must
// be in the frame the lens mounts are given in: the IMU's (armap-map's trajectory after its IMU
// mount; docs/mapping.md "The IMU's frame").
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/types/capture_event.hpp"
#include "armap/types/pose.hpp"
#include "armap/types/time.hpp"

namespace armap::mapping {

struct LensPose {
  std::uint32_t capture_id = 0;
  int lens = 0;         // index in the rig's camera.lenses (bit of the capture's lens_mask)
  std::string lens_id;  // the rig's lens id ("cam0")
  TstUs tst_us = 0;     // the shutter instant
  std::string file;     // the capture's file named lens<k>.* (bundle-relative), empty when none
  Pose3d T_map_cam;
};

struct LensPoses {
  std::vector<LensPose> poses;       // capture order, lens order within a capture
  std::vector<std::string> skipped;  // one sentence per capture that got no pose, saying why
};

// stamps strictly increasing, one pose each. A capture outside [first stamp, last stamp], or whose
// two neighbouring sweeps are more than max_gap_s apart (the odometry lost or a lidar gap), gets no
// pose; neither does a lens bit without a lens in the rig. std::invalid_argument when stamps and
// poses differ in number.
LensPoses lens_poses(std::span<const TstUs> stamps, std::span<const Pose3d> T_map_base,
                     std::span<const CaptureEvent> captures, const config::CameraConfig& camera,
                     double max_gap_s = 0.25);

}  // namespace armap::mapping
