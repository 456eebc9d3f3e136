// The Kannala-Brandt fisheye model (OpenCV's cv::fisheye, COLMAP's OPENCV_FISHEYE): the rig's
// lenses (rig.md). A ray at angle theta from the optical axis lands at distorted angle
// theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8) from the principal
// point, in the ray's azimuth: u = fx theta_d x / r + cx, v = fy theta_d y / r + cy (r = |(x, y)|).
// Optical frame: z forward, x right, y down. The model is used only where theta_d grows with
// theta (max_theta): beyond, two rays would share a pixel.
#pragma once

#include <optional>

#include <Eigen/Core>

namespace armap {

struct KannalaBrandt {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double k1 = 0, k2 = 0, k3 = 0, k4 = 0;
};

// theta_d of a ray at theta from the axis.
double kb_distort(const KannalaBrandt& m, double theta);
// The largest theta (up to pi) below which theta_d grows with theta: the model's field of view.
double kb_max_theta(const KannalaBrandt& m);

// A lens's model with its field of view worked out once (per-pixel use: rendering, depth maps).
class FisheyeModel {
 public:
  explicit FisheyeModel(const KannalaBrandt& m) : m_(m), max_theta_(kb_max_theta(m)), max_theta_d_(kb_distort(m, max_theta_)) {}

  // The pixel (u, v: column, row; pixel centres at integers) of a point in the optical frame;
  // nullopt for the projection centre itself, a non-finite point or one beyond max_theta().
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_cam) const;
  // The unit ray (optical frame) that lands at pixel (u, v); nullopt beyond max_theta() or with a
  // zero focal length.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel) const;

  double max_theta() const { return max_theta_; }
  const KannalaBrandt& intrinsics() const { return m_; }

 private:
  KannalaBrandt m_;
  double max_theta_, max_theta_d_;
};

}  // namespace armap
