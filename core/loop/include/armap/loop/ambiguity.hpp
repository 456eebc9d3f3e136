// Is the registered pose the only one that fits? Repeating bays, a row of identical doors or a
// corridor give several poses that explain the same two clouds about equally well; GICP returns
// the one whose basin its start was in. The test registers again from starts moved off the result
// along the registration's two weakest translation directions (those least pinned down: a
// corridor's axis, a hall's bay direction) and rotated about the vertical, and calls the place
// ambiguous when a start converges to a clearly different pose that fits about as well. "Fits" is
// counted on the surfaces that notice the move between the two poses (surface_agreement.hpp,
// facing_inliers): with all points counted, a pose 1.5 m off in an office kept 76-82 % of GICP's
// inliers, with the vertical surfaces 64-78 % (README "Ambiguity").
#pragma once

#include "armap/gicp/gicp.hpp"
#include <optional>

#include "armap/loop/drift_model.hpp"
#include "armap/loop/surface_agreement.hpp"

namespace armap::loop {

struct AmbiguityParams {
  bool enabled = true;
  double shift_m = 1.5;           // along each weak direction, both signs: beyond GICP's ~1 m basin, within 2 m
  double yaw_rad = 0.35;          // 20 deg both ways about the source's z (up for a backpack submap)
  // A converged alternative further than this from the registered pose is "clearly different".
  double distinct_translation_m = 0.3;
  double distinct_rotation_rad = 0.035;  // 2 deg
  // ... and makes the place ambiguous when it keeps at least this share of the registration's
  // inliers on the faces across the move (a turn on the spot: on the vertical surfaces).
  double min_inlier_share = 0.8;
  int max_iterations = 10;        // per restart (the main registration converges in 4-8 steps)
};

struct AmbiguityResult {
  bool tested = false;
  int starts = 0;                // restarts made
  int distinct = 0;              // restarts that converged clearly elsewhere
  // The distinct alternative that fits best: its share (above), and how far it is from the
  // registered pose (zero when there is none).
  double best_alternative_inlier_share = 0;
  double best_alternative_translation_m = 0, best_alternative_rotation_rad = 0;
  bool ambiguous = false;
};

// std::invalid_argument for non-positive or non-finite sizes, a share outside (0, 1], iterations < 1.
void validate(const AmbiguityParams& params);

// The weakest translation directions of a registration: eigenvectors of the translation's marginal
// information (the Schur complement of the rotation block), in source axes, weakest first.
Eigen::Matrix3d weak_translation_directions(const gicp::Matrix6d& information);

// `registered` is GICP's result for (target, source) and `agreement` its surface agreement. The
// restarts use gicp_params with max_iterations replaced by params.max_iterations.
// odometry_bound: when the odometry check is on, only alternatives the odometry cannot rule out
// matter: the starts are moved by at most the bound (shift and yaw), a kind of start the bound
// leaves no room for (not beyond the distinct thresholds) is skipped, and an alternative beyond the
// bound from the registered pose is not counted. On a short walk the bound is 0.4-0.9 m, so the
// restarts are short and cheap; on a long walk, or without the odometry, they are the full 1.5 m.
AmbiguityResult test_ambiguity(const gicp::PreparedCloud& target, const gicp::PreparedCloud& source,
                               const gicp::GicpResult& registered, const SurfaceAgreement& agreement,
                               const gicp::GicpParams& gicp_params, const AmbiguityParams& params,
                               const SurfaceAgreementParams& surface = {},
                               const std::optional<DriftBound>& odometry_bound = std::nullopt);

}  // namespace armap::loop
