// A COLMAP text model (https://colmap.github.io/format.html "Text format"): cameras.txt,
// images.txt and points3D.txt in one folder, the sparse model hloc and other localisation
// pipelines load. Poses in images.txt are world-to-camera (COLMAP's convention), quaternion
// written w first; a camera's PARAMS are the model's (OPENCV_FISHEYE: fx fy cx cy k1 k2 k3 k4, the
// rig's Kannala-Brandt). Points carry no track (no 2D observations) until images are matched.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "armap/types/pose.hpp"

namespace armap::io {

struct ColmapCamera {
  std::uint32_t id = 0;
  std::string model;  // "OPENCV_FISHEYE"
  int width = 0, height = 0;
  std::vector<double> params;
};

struct ColmapImage {
  std::uint32_t id = 0;
  Pose3d T_cam_world;  // world (map) -> camera
  std::uint32_t camera_id = 0;
  std::string name;  // relative to the images folder
};

// Writes DIR/cameras.txt, DIR/images.txt, DIR/points3D.txt durably (DIR is created). IoError
// naming the file on a write error; std::invalid_argument for a name with whitespace or a newline
// (COLMAP's text format splits on spaces) or an image of a camera that is not listed.
void write_colmap_text(const std::string& dir, std::span<const ColmapCamera> cameras,
                       std::span<const ColmapImage> images, std::span<const Eigen::Vector3f> points);

// Read back (what the tests and armap-eval compare): IoError "FILE:LINE: ..." for a malformed line.
std::vector<ColmapCamera> read_colmap_cameras(const std::string& path);
std::vector<ColmapImage> read_colmap_images(const std::string& path);

}  // namespace armap::io
