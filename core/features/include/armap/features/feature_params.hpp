// Parameters and per-point labels of the improved LOAM feature extraction (paper IV-B, eq. 1-4).
//
// The paper's thresholds are kept as named constants; where a default differs from the paper the
// reason and the measurement are in core/features/README.md.
#pragma once

#include <cstdint>
#include <vector>

#include "armap/types/point.hpp"

namespace armap::features {

// Paper eq. 3 and eq. 4 as printed.
inline constexpr double kPaperAlphaEdge = 0.005;
inline constexpr double kPaperBetaEdgeRad = 2.09;
inline constexpr double kPaperAlphaPlanar = 0.0002;
inline constexpr double kPaperBetaPlanarRad = 2.62;
inline constexpr double kPaperR1 = 0.014;
inline constexpr double kPaperGamma1M = 0.33;
// Printed as "5.72 rad" and "0.57 rad". An angle between two vectors is at most pi, so 5.72 rad
// cannot be meant; both numbers are degrees (a unit slip), see kTheta1Rad / kTheta2Rad.
inline constexpr double kPaperTheta1AsPrinted = 5.72;
inline constexpr double kPaperTheta2AsPrinted = 0.57;
// theta1 = 5.72 deg = 0.0998 rad: LOAM's occlusion test (loam_velodyne scanRegistration) marks a
// depth jump only when the chord between the unit rays, ~ the angle between them, is < 0.1 rad;
// r1 = 0.014 = sqrt(0.0002) and gamma1 = 0.33 ~ sqrt(0.1) are that same code's other two numbers,
// so the paper's eq. 4 is LOAM's filter with its constants, and 0.1 rad = 5.73 deg.
inline constexpr double kTheta1Rad = 5.72 * 0.017453292519943295;
// theta2 = 0.57 deg = 0.00995 rad: the rays to two neighbouring returns of one ring are one
// azimuth step apart (0.2 deg at 600 rpm, 0.4 deg at 1200 rpm); more than 0.57 deg means returns
// are missing between them (shadow behind an occluder, sky, glass), i.e. an occluded region.
// Read as radians (32.7 deg) the test could never fire between neighbours of one ring.
inline constexpr double kTheta2Rad = 0.57 * 0.017453292519943295;

struct FeatureParams {
  int neighbours_per_side = 5;                                             // |P_l| = |P_r|; P_n = P_l u P_r (eq. 1, 2)
  double alpha_edge = kPaperAlphaEdge, beta_edge_rad = kPaperBetaEdgeRad;  // eq. 3
  // Also required of an edge: |sum_j (p_j - p_i)| / |P_n| (c1 without the division by |p_i|, the
  // point's mean offset from its neighbours) above this. c1 alone divides range noise by the
  // range, so within ~3 m a 1 cm-noise plane passes alpha_e (README: "Edge noise floor"). 0: off.
  // 0.04 = 4 sigma of the simulated 1 cm range noise: measured false edges 79 % -> 6 % (office).
  // Scale it with the sensor's range noise.
  double min_edge_offset_m = 0.04;
  // The paper's alpha_p = 0.0002 passes a plane under 1 cm range noise only where the noise
  // cancels: ~660 planars per lidar rotation (office, campus), picked by chance. 0.002 fills the
  // sector quota (~3800) at the same or a lower false-planar rate (README: "Planar threshold").
  double alpha_planar = 0.002, beta_planar_rad = kPaperBetaPlanarRad;
  double r1 = kPaperR1, gamma1_m = kPaperGamma1M, theta1_rad = kTheta1Rad, theta2_rad = kTheta2Rad;  // eq. 4
  bool use_curve_angle = true;  // false: c1 only (plain LOAM), for the ablation
  bool use_filters = true;      // false: no eq. 4 filters, for the ablation
  double min_range_m = 0.5, max_range_m = 100.0;
  // Returns of one ring whose rays are further apart than this are never neighbours (a gap of
  // missing returns: 5 azimuth steps at 600 rpm); applies with and without the eq. 4 filters.
  double max_neighbour_gap_rad = 0.017453292519943295;
  int sectors_per_ring = 6;  // LOAM-style even spread: at most N features per sector
  // Measured (README): with the noise floor the edge cap rarely binds (96 edges per office
  // rotation of 384 possible); 40 planars a sector give ~3800 per rotation, well above the few
  // hundred registration needs; the planar sort is the largest cost (20: -0.2 ms for two lidars).
  int max_edges_per_sector = 4, max_planars_per_sector = 40;
  // After a feature is taken, this many points on each side are not taken as the same kind
  // (LOAM's non-maximum suppression, so features spread along the ring).
  int edge_suppression_points = 5, planar_suppression_points = 2;
};

enum class PointClass : std::uint8_t { kUnused, kEdge, kPlanar, kOutlier, kDepthDiscontinuity, kOccluded, kInvalid };
const char* to_string(PointClass c);

struct FeatureCounts {
  std::uint32_t points = 0, edges = 0, planars = 0, outliers = 0, depth_discontinuities = 0, occluded = 0, invalid = 0;

  FeatureCounts& operator+=(const FeatureCounts& o) {
    points += o.points;
    edges += o.edges;
    planars += o.planars;
    outliers += o.outliers;
    depth_discontinuities += o.depth_discontinuities;
    occluded += o.occluded;
    invalid += o.invalid;
    return *this;
  }
};

struct ScanFeatures {
  std::vector<LidarPoint> edges, planars;
  FeatureCounts counts;
};

}  // namespace armap::features
