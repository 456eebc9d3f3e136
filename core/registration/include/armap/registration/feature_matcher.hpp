// A feature's correspondence in the local map (Zhang & Singh 2014, sec. VI), the same for every user
// of the map: the scan-to-map registration and the lidar mount calibration.
//
// An edge feature meets the line through its nearest map edges, a planar feature the plane through
// its nearest map planar points. Either way the residual is the feature's offset from that point
// measured along one (plane normal) or two (perpendiculars of the line) unit axes, so both kinds go
// through one Gauss-Newton loop.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "armap/types/feature_kind.hpp"
#include "armap/registration/feature_map.hpp"

namespace armap::registration {

struct MatchParams {
  int neighbours = 8;                 // LOAM uses 5 (README: "Correspondences")
  float max_correspondence_m = 1.0f;  // every neighbour within this of the feature
  double line_eigen_ratio = 3.0;      // LOAM: largest neighbour eigenvalue > 3x the middle one
  double plane_max_distance_m = 0.03;  // every neighbour within this of the fitted plane (README)
  // Tell a thin wall's two faces apart by the side each was seen from (README "Sides of thin
  // walls"); off: every map point meets every query (the ablation, and LOAM's behaviour).
  bool wall_sides = true;
};

struct Correspondence {
  Eigen::Vector3d point;                // on the line / plane
  std::array<Eigen::Vector3d, 2> axes;  // unit residual axes: a plane uses axes[0] only
  int axis_count = 0;
};

class FeatureMatcher {
 public:
  explicit FeatureMatcher(const MatchParams& params = {});

  // q_map: the feature in the map frame; view, when given, the unit direction from it to the sensor
  // that saw it. No match: too few neighbours within reach, or they are not a line / plane, or (with
  // a view) the plane was seen from its other side: a thin wall's far face is not the near one.
  std::optional<Correspondence> match(const FeatureMap& map, FeatureKind kind, const Eigen::Vector3f& q_map,
                                      const Eigen::Vector3f* view = nullptr);

  const MatchParams& params() const { return params_; }

 private:
  std::optional<Correspondence> match_plane(const FeatureMap& map, const Eigen::Vector3f& q_map,
                                           const Eigen::Vector3f* view, bool own_side_only);

  MatchParams params_;
  std::vector<Eigen::Vector3f> neighbours_;
  std::vector<Eigen::Vector3f> neighbour_views_;
  int last_found_ = 0;  // neighbours the last plane search found
};

}  // namespace armap::registration
