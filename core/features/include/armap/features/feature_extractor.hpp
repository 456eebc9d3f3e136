// Edge and planar features of one lidar rotation (paper IV-B, eq. 1-4), LOAM-style.
//
// Per ring (and return), points are ordered by firing time; a point's neighbours P_l, P_r are the
// `neighbours_per_side` returns before and after it on that ring. A run of returns is cut where
// the rays of two consecutive returns are more than max_neighbour_gap_rad apart (the driver drops
// no-return points, so a gap in azimuth is the only sign of missing returns); points whose
// neighbourhood does not fit in one run are not classified.
//
//   c1 = |sum_{j in P_n} (p_j - p_i)| / (|P_n| |p_i|)                              (eq. 1)
//   c2 = angle(mean_l(p_l) - p_i, mean_r(p_r) - p_i)                                (eq. 2)
//   edge: c1 > alpha_e and c2 < beta_e;  planar: c1 < alpha_p and c2 > beta_p     (eq. 3)
//   and for an edge also |sum_j (p_j - p_i)| / |P_n| > min_edge_offset_m (the range-noise floor)
//   filters (eq. 4), with the readings explained in feature_params.hpp:
//     outlier:             |p_i - p_{i-1}| / |p_i| > r1 and |p_i - p_{i+1}| / |p_i| > r1
//     depth discontinuity: two consecutive returns with | |p_k| - |p_k+1| | > gamma1 and rays
//                          closer than theta1: the far one and the neighbours_per_side returns
//                          beyond it are rejected (their c1 sees the occluder, not their surface)
//     occluded:            a consecutive pair inside P_n u {p_i} with rays more than theta2 apart
// Then at most max_*_per_sector features per ring sector, strongest first (largest c1 for edges,
// smallest for planars), with non-maximum suppression along the ring.
//
// Deterministic (ties broken by position), no allocation once the buffers have grown to the
// largest scan seen. Non-finite points, points outside [min_range_m, max_range_m] and rings >= 128
// are kInvalid and never anyone's neighbour.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "armap/types/scan.hpp"
#include "armap/features/feature_params.hpp"

namespace armap::features {

inline constexpr int kMaxRings = 128;

class FeatureExtractor {
 public:
  // std::invalid_argument for parameters that cannot work (non-positive counts, non-finite or
  // negative thresholds, min_range_m >= max_range_m).
  explicit FeatureExtractor(const FeatureParams& params = {});

  // scan: one lidar's rotation in its own lidar frame (range = |p|), points in any order. Output
  // points are copies of the input points (every LidarPoint field kept), ordered by ring, return
  // and firing time. classes (optional) gets one PointClass per input point, in input order.
  void extract(const Scan& scan, ScanFeatures& out, std::vector<PointClass>* classes = nullptr);

  const FeatureParams& params() const { return params_; }

 private:
  void order_by_ring(const Scan& scan);
  void score_run(std::uint32_t begin, std::uint32_t end);
  void filter_run(std::uint32_t begin, std::uint32_t end);
  void select_run(std::uint32_t begin, std::uint32_t end);
  void pick_sector(std::uint32_t begin, std::uint32_t end, bool edges);

  FeatureParams params_;
  float gap_chord2_ = 0, theta1_chord2_ = 0, theta2_chord2_ = 0;  // (2 sin(theta / 2))^2, inf if theta >= pi
  double cos_beta_edge_ = 0, cos_beta_planar_ = 0;

  // Per ordered position (order_[pos] = input index).
  std::vector<std::uint32_t> order_;
  std::vector<float> x_, y_, z_, range_, inv_range_;
  std::vector<float> ray_gap_chord2_;               // squared chord between the unit rays of pos, pos + 1
  std::vector<std::uint32_t> run_begin_, run_end_;  // neighbour run [begin, end) holding pos
  std::vector<double> sum_x_, sum_y_, sum_z_;       // prefix sums over the ring (size + 1)
  std::vector<float> c1_;
  std::vector<PointClass> label_;
  std::vector<std::uint8_t> candidate_;  // 1 edge candidate, 2 planar candidate
  std::vector<std::uint8_t> blocked_;
  std::vector<std::uint32_t> wide_prefix_;  // per ring bucket, for the occluded test
  std::vector<std::uint64_t> sector_keys_;
  std::vector<std::int16_t> bucket_;  // per input point, -1 invalid
  std::array<std::uint32_t, 2 * kMaxRings + 1> bucket_start_{};
};

}  // namespace armap::features
