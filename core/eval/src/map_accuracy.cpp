#include "armap/eval/map_accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>

#include "armap/eval/trajectory.hpp"

namespace armap::eval {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::size_t kSpacingProbes = 20000;
constexpr double kHuberM = 0.05;  // ICP residuals beyond this are down-weighted: walls a few cm off a door frame
constexpr std::size_t kMinAlignmentPairs = 100;

double median_spacing(const std::vector<Eigen::Vector3f>& points, const gicp::KdTree& tree) {
  const std::size_t stride = std::max<std::size_t>(1, points.size() / kSpacingProbes);
  std::vector<float> nn;
  gicp::Neighbour out[2];
  for (std::size_t i = 0; i < points.size(); i += stride) {
    if (!gicp::usable_point(points[i])) continue;
    // k = 2: the first neighbour is the sample itself (or a duplicate at distance 0).
    if (tree.knn(points[i], 2, kInf, out) == 2) nn.push_back(std::sqrt(out[1].distance_sq));
  }
  if (nn.empty()) return 0.0;
  auto mid = nn.begin() + static_cast<std::ptrdiff_t>(nn.size() / 2);
  std::nth_element(nn.begin(), mid, nn.end());
  return double(*mid);
}

double quantile_of_sorted(const std::vector<float>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  return double(sorted[static_cast<std::size_t>(std::lround(q * double(sorted.size() - 1)))]);
}

}  // namespace

const char* to_string(MapDistance d) {
  return d == MapDistance::kPointToPlane ? "point_to_plane" : "nearest_point";
}

GroundTruthSurface::GroundTruthSurface(std::vector<Eigen::Vector3f> points, std::vector<Eigen::Vector3f> normals,
                                       double spacing_m)
    : points_(std::move(points)), normals_(std::move(normals)) {
  if (!normals_.empty() && normals_.size() != points_.size()) {
    throw EvalError("ground truth: " + std::to_string(normals_.size()) + " normals for " +
                    std::to_string(points_.size()) + " points");
  }
  if (!(spacing_m >= 0)) throw EvalError("ground truth: the sample spacing must be >= 0 (0: measure it)");
  tree_ = gicp::KdTree(points_);
  if (tree_.empty()) throw EvalError("ground truth: no usable point (empty, or every point non-finite)");
  spacing_m_ = spacing_m > 0 ? spacing_m : median_spacing(points_, tree_);
}

float GroundTruthSurface::distance(const Eigen::Vector3f& p, float search_m) const {
  const gicp::Neighbour nb = tree_.nearest(p, search_m * search_m);
  if (nb.index < 0) return kInf;
  const Eigen::Vector3f d = p - points_[static_cast<std::size_t>(nb.index)];
  if (normals_.empty()) return d.norm();
  const float along = normals_[static_cast<std::size_t>(nb.index)].dot(d);
  const float tangential_sq = d.squaredNorm() - along * along;
  const auto s = static_cast<float>(spacing_m_);
  return tangential_sq <= s * s ? std::abs(along) : d.norm();
}

MapAccuracy evaluate_map(const GroundTruthSurface& gt, std::span<const Eigen::Vector3f> estimate,
                         std::span<const Eigen::Vector3f> visible, const MapAccuracyParams& params) {
  if (!(params.ignore_above_m > 0 && params.ignore_above_m <= 10)) {
    throw EvalError("map accuracy: ignore_above_m must be in (0, 10] m");
  }
  if (!(params.complete_within_m > 0 && params.complete_within_m <= 1)) {
    throw EvalError("map accuracy: complete_within_m must be in (0, 1] m");
  }
  MapAccuracy r;
  r.distance = gt.kind();
  r.gt_spacing_m = gt.spacing_m();
  r.error_m.resize(estimate.size());
  const auto ignore = static_cast<float>(params.ignore_above_m);
  // Far enough that a point ignore_above_m off the plane still finds its nearest sample.
  const auto search = static_cast<float>(params.ignore_above_m + 2 * gt.spacing_m());
  std::vector<float> kept;
  kept.reserve(estimate.size());
  double sum = 0, sum_sq = 0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    if (!gicp::usable_point(estimate[i])) {
      r.error_m[i] = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    ++r.stats.points;
    const float e = gt.distance(estimate[i], search);
    r.error_m[i] = e;
    if (e > ignore) continue;
    kept.push_back(e);
    sum += double(e);
    sum_sq += double(e) * double(e);
  }
  MapErrorStats& s = r.stats;
  s.kept = kept.size();
  s.ignored = s.points - s.kept;
  s.ignored_fraction = s.points > 0 ? double(s.ignored) / double(s.points) : 0.0;
  if (!kept.empty()) {
    std::sort(kept.begin(), kept.end());
    s.mean_m = sum / double(kept.size());
    s.rms_m = std::sqrt(sum_sq / double(kept.size()));
    // Even count: the mean of the middle two, as numpy.median and error_stats().
    const std::size_t n = kept.size();
    s.median_m = n % 2 == 1 ? double(kept[n / 2]) : 0.5 * (double(kept[n / 2 - 1]) + double(kept[n / 2]));
    s.p90_m = quantile_of_sorted(kept, 0.9);
    s.max_m = double(kept.back());
  }
  if (!visible.empty()) {
    const gicp::KdTree est_tree(estimate);
    const auto within_sq = static_cast<float>(params.complete_within_m * params.complete_within_m);
    std::int32_t hint = -1;
    r.visible_covered.assign(visible.size(), 0);
    for (std::size_t i = 0; i < visible.size(); ++i) {
      const Eigen::Vector3f& v = visible[i];
      if (!gicp::usable_point(v)) continue;
      ++r.visible_samples;
      if (est_tree.empty()) continue;
      const gicp::Neighbour nb = est_tree.nearest(v, within_sq, hint);
      if (nb.index >= 0) {
        ++r.covered_samples;
        r.visible_covered[i] = 1;
        hint = nb.index;
      }
    }
    r.completeness = r.visible_samples > 0 ? double(r.covered_samples) / double(r.visible_samples) : 0.0;
  }
  return r;
}

std::vector<RangeCompleteness> completeness_by_range(std::span<const Eigen::Vector3f> visible,
                                                     std::span<const std::uint8_t> covered,
                                                     std::span<const Eigen::Vector3f> walk,
                                                     std::span<const double> ranges_m) {
  if (covered.size() != visible.size()) throw EvalError("completeness_by_range: one covered flag per visible sample expected");
  std::vector<RangeCompleteness> out;
  for (double r : ranges_m) out.push_back({r, 0, 0, 0.0});
  std::vector<Eigen::Vector3f> path;
  for (const Eigen::Vector3f& w : walk) {
    if (gicp::usable_point(w)) path.push_back(w);
  }
  if (path.empty() || out.empty()) return out;
  const gicp::KdTree tree(path);
  double widest = 0;
  for (double r : ranges_m) widest = std::max(widest, r);
  const auto widest_sq = static_cast<float>(widest * widest);
  std::int32_t hint = -1;
  for (std::size_t i = 0; i < visible.size(); ++i) {
    if (!gicp::usable_point(visible[i])) continue;
    const gicp::Neighbour nb = tree.nearest(visible[i], widest_sq, hint);
    if (nb.index < 0) continue;
    hint = nb.index;
    const double d = std::sqrt(static_cast<double>(nb.distance_sq));
    for (RangeCompleteness& band : out) {
      if (d > band.range_m) continue;
      ++band.visible_samples;
      band.covered_samples += covered[i];
    }
  }
  for (RangeCompleteness& band : out) {
    band.completeness = band.visible_samples > 0 ? double(band.covered_samples) / double(band.visible_samples) : 0.0;
  }
  return out;
}

std::vector<Eigen::Vector3f> transform_points(std::span<const Eigen::Vector3f> points, const Pose3d& T) {
  const Eigen::Matrix3f R = T.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  for (const Eigen::Vector3f& p : points) out.push_back(R * p + t);
  return out;
}

MapAlignment align_map(const GroundTruthSurface& gt, std::span<const Eigen::Vector3f> estimate,
                       const MapAlignmentParams& params) {
  if (gt.normals().empty()) throw EvalError("map alignment: the ground truth has no normals (point-to-plane ICP)");
  if (!(params.max_correspondence_m > 0) || params.max_iterations < 1 || params.max_points < kMinAlignmentPairs) {
    throw EvalError("map alignment: max_correspondence_m > 0, max_iterations >= 1, max_points >= 100 needed");
  }
  std::vector<Eigen::Vector3f> used;
  const std::size_t stride = std::max<std::size_t>(1, (estimate.size() + params.max_points - 1) / params.max_points);
  for (std::size_t i = 0; i < estimate.size(); i += stride) {
    if (gicp::usable_point(estimate[i])) used.push_back(estimate[i]);
  }
  MapAlignment a;
  a.points_used = used.size();
  const auto max_sq = static_cast<float>(params.max_correspondence_m * params.max_correspondence_m);
  const auto& gp = gt.points();
  const auto& gn = gt.normals();
  std::vector<std::int32_t> hints(used.size(), -1);

  // One pass: the normal equations of the point-to-plane residuals at T (left perturbation:
  // T <- (so3_exp(w), v) * T), and the correspondences' count and RMS residual.
  const auto pass = [&](const Pose3d& T, Eigen::Matrix<double, 6, 6>& H, Eigen::Matrix<double, 6, 1>& g,
                        std::size_t& pairs) {
    H.setZero();
    g.setZero();
    pairs = 0;
    double sum_sq = 0;
    const Eigen::Matrix3d R = T.rotation_matrix();
    for (std::size_t i = 0; i < used.size(); ++i) {
      const Eigen::Vector3d p = R * used[i].cast<double>() + T.translation();
      const gicp::Neighbour nb = gt.tree().nearest(p.cast<float>(), max_sq, hints[i]);
      if (nb.index < 0) continue;
      hints[i] = nb.index;
      const auto k = static_cast<std::size_t>(nb.index);
      const Eigen::Vector3d n = gn[k].cast<double>();
      const double res = n.dot(p - gp[k].cast<double>());
      Eigen::Matrix<double, 6, 1> J;
      J << p.cross(n), n;
      const double w = std::abs(res) <= kHuberM ? 1.0 : kHuberM / std::abs(res);
      H += w * J * J.transpose();
      g += w * res * J;
      sum_sq += res * res;
      ++pairs;
    }
    return pairs > 0 ? std::sqrt(sum_sq / double(pairs)) : 0.0;
  };

  Pose3d T = Pose3d::identity();
  Eigen::Matrix<double, 6, 6> H;
  Eigen::Matrix<double, 6, 1> g;
  std::size_t pairs = 0;
  a.rms_before_m = pass(T, H, g, pairs);
  if (pairs < kMinAlignmentPairs) {
    throw EvalError("map alignment: only " + std::to_string(pairs) + " estimated points lie within " +
                    std::to_string(params.max_correspondence_m) +
                    " m of the ground truth at the start (needs 100): is the map in the ground truth's frame?");
  }
  for (int it = 0; it < params.max_iterations; ++it) {
    // A tiny damping keeps a direction the surfaces do not constrain (one flat floor) from jumping.
    H.diagonal().array() += 1e-9 * H.diagonal().maxCoeff();
    const Eigen::Matrix<double, 6, 1> step = -H.ldlt().solve(g);
    if (!step.allFinite()) break;
    T = Pose3d(so3_exp(step.head<3>()), step.tail<3>()) * T;
    a.iterations = it + 1;
    const bool small = step.head<3>().norm() < params.converged_rotation_rad &&
                       step.tail<3>().norm() < params.converged_translation_m;
    a.rms_after_m = pass(T, H, g, pairs);
    if (small) {
      a.converged = true;
      break;
    }
  }
  a.correspondences = pairs;
  a.T_gt_est = T;
  return a;
}

}  // namespace armap::eval
