#include "armap/features/feature_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace armap::features {
namespace {

// Squared chord between unit vectors an angle theta apart (2 - 2 cos theta); comparing squared
// chords avoids an asin and a sqrt per pair. Infinite when no pair of rays can be that far apart.
float chord2_of(double theta_rad) {
  if (theta_rad >= std::numbers::pi) return std::numeric_limits<float>::infinity();
  const double chord = 2.0 * std::sin(0.5 * theta_rad);
  return static_cast<float>(chord * chord);
}

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("FeatureParams: ") + what);
}

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

float distance2(const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z, std::uint32_t a,
                std::uint32_t b) {
  const float dx = x[a] - x[b], dy = y[a] - y[b], dz = z[a] - z[b];
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

const char* to_string(PointClass c) {
  switch (c) {
    case PointClass::kUnused:
      return "unused";
    case PointClass::kEdge:
      return "edge";
    case PointClass::kPlanar:
      return "planar";
    case PointClass::kOutlier:
      return "outlier";
    case PointClass::kDepthDiscontinuity:
      return "depth_discontinuity";
    case PointClass::kOccluded:
      return "occluded";
    case PointClass::kInvalid:
      return "invalid";
  }
  return "?";
}

FeatureExtractor::FeatureExtractor(const FeatureParams& params) : params_(params) {
  require(params.neighbours_per_side >= 1 && params.neighbours_per_side <= 64, "neighbours_per_side must be 1..64");
  require(finite_nonneg(params.alpha_edge) && finite_nonneg(params.alpha_planar), "alpha_* must be finite, >= 0");
  require(finite_nonneg(params.beta_edge_rad) && finite_nonneg(params.beta_planar_rad), "beta_* must be finite, >= 0");
  require(finite_nonneg(params.r1) && finite_nonneg(params.gamma1_m), "r1 and gamma1_m must be finite, >= 0");
  require(finite_nonneg(params.theta1_rad) && finite_nonneg(params.theta2_rad), "theta* must be finite, >= 0");
  require(finite_nonneg(params.min_edge_offset_m), "min_edge_offset_m must be finite, >= 0");
  require(params.max_neighbour_gap_rad > 0.0 && std::isfinite(params.max_neighbour_gap_rad),
          "max_neighbour_gap_rad must be finite, > 0");
  require(std::isfinite(params.min_range_m) && std::isfinite(params.max_range_m) && params.min_range_m >= 0.0 &&
              params.min_range_m < params.max_range_m,
          "need 0 <= min_range_m < max_range_m");
  require(params.sectors_per_ring >= 1 && params.sectors_per_ring <= 360, "sectors_per_ring must be 1..360");
  require(params.max_edges_per_sector >= 0 && params.max_planars_per_sector >= 0, "max_*_per_sector must be >= 0");
  require(params.edge_suppression_points >= 0 && params.planar_suppression_points >= 0,
          "*_suppression_points must be >= 0");
  gap_chord2_ = chord2_of(params.max_neighbour_gap_rad);
  theta1_chord2_ = chord2_of(params.theta1_rad);
  theta2_chord2_ = chord2_of(params.theta2_rad);
  cos_beta_edge_ = std::cos(std::min(params.beta_edge_rad, std::numbers::pi));
  cos_beta_planar_ = std::cos(std::min(params.beta_planar_rad, std::numbers::pi));
}

void FeatureExtractor::extract(const Scan& scan, ScanFeatures& out, std::vector<PointClass>* classes) {
  out.edges.clear();
  out.planars.clear();
  out.counts = {};
  out.counts.points = static_cast<std::uint32_t>(scan.points.size());

  order_by_ring(scan);
  const auto n = static_cast<std::uint32_t>(order_.size());
  out.counts.invalid = out.counts.points - n;

  for (std::size_t b = 0; b + 1 < bucket_start_.size(); ++b) {
    const std::uint32_t begin = bucket_start_[b], end = bucket_start_[b + 1];
    if (begin == end) continue;
    score_run(begin, end);
    if (params_.use_filters) filter_run(begin, end);
    select_run(begin, end);
  }

  for (std::uint32_t pos = 0; pos < n; ++pos) {
    const LidarPoint& p = scan.points[order_[pos]];
    switch (label_[pos]) {
      case PointClass::kEdge:
        out.edges.push_back(p);
        break;
      case PointClass::kPlanar:
        out.planars.push_back(p);
        break;
      case PointClass::kOutlier:
        ++out.counts.outliers;
        break;
      case PointClass::kDepthDiscontinuity:
        ++out.counts.depth_discontinuities;
        break;
      case PointClass::kOccluded:
        ++out.counts.occluded;
        break;
      default:
        break;
    }
  }
  out.counts.edges = static_cast<std::uint32_t>(out.edges.size());
  out.counts.planars = static_cast<std::uint32_t>(out.planars.size());

  if (classes) {
    classes->assign(scan.points.size(), PointClass::kInvalid);
    for (std::uint32_t pos = 0; pos < n; ++pos) (*classes)[order_[pos]] = label_[pos];
  }
}

// Counting sort of the valid points by (ring, return), then by firing time inside each bucket.
// The RS-16 driver emits block-major order, which is already time-ordered per ring, so the sort
// is usually skipped.
void FeatureExtractor::order_by_ring(const Scan& scan) {
  const std::size_t n_in = scan.points.size();
  const double min2 = params_.min_range_m * params_.min_range_m, max2 = params_.max_range_m * params_.max_range_m;
  auto bucket_of = [&](const LidarPoint& p) -> int {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return -1;
    if (p.ring >= kMaxRings || p.return_index > 1) return -1;
    const double x = static_cast<double>(p.x), y = static_cast<double>(p.y), z = static_cast<double>(p.z);
    const double r2 = x * x + y * y + z * z;
    if (!(r2 >= min2 && r2 <= max2)) return -1;
    return 2 * p.ring + p.return_index;
  };
  std::array<std::uint32_t, 2 * kMaxRings> count{};
  std::uint32_t valid = 0;
  bucket_.resize(n_in);
  for (std::size_t i = 0; i < n_in; ++i) {
    const int b = bucket_of(scan.points[i]);
    bucket_[i] = static_cast<std::int16_t>(b);
    if (b >= 0) {
      ++count[static_cast<std::size_t>(b)];
      ++valid;
    }
  }
  bucket_start_[0] = 0;
  for (std::size_t b = 0; b < count.size(); ++b) bucket_start_[b + 1] = bucket_start_[b] + count[b];
  order_.resize(valid);
  std::array<std::uint32_t, 2 * kMaxRings> fill{};
  for (std::size_t i = 0; i < n_in; ++i) {
    const int b = bucket_[i];
    if (b < 0) continue;
    const auto bu = static_cast<std::size_t>(b);
    order_[bucket_start_[bu] + fill[bu]++] = static_cast<std::uint32_t>(i);
  }
  const auto by_time = [&](std::uint32_t a, std::uint32_t b) {
    const std::int32_t ta = scan.points[a].dt_ns, tb = scan.points[b].dt_ns;
    return ta != tb ? ta < tb : a < b;
  };
  for (std::size_t b = 0; b < count.size(); ++b) {
    const auto first = order_.begin() + bucket_start_[b], last = order_.begin() + bucket_start_[b + 1];
    if (!std::is_sorted(first, last, by_time)) std::sort(first, last, by_time);
  }

  x_.resize(valid);
  y_.resize(valid);
  z_.resize(valid);
  range_.resize(valid);
  inv_range_.resize(valid);
  ray_gap_chord2_.resize(valid);
  run_begin_.resize(valid);
  run_end_.resize(valid);
  sum_x_.resize(valid + 1);
  sum_y_.resize(valid + 1);
  sum_z_.resize(valid + 1);
  c1_.resize(valid);
  label_.assign(valid, PointClass::kUnused);
  candidate_.assign(valid, 0);
  blocked_.assign(valid, 0);
  sum_x_[0] = sum_y_[0] = sum_z_[0] = 0.0;
  for (std::uint32_t pos = 0; pos < valid; ++pos) {
    const LidarPoint& p = scan.points[order_[pos]];
    x_[pos] = p.x;
    y_[pos] = p.y;
    z_[pos] = p.z;
    range_[pos] = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    inv_range_[pos] = 1.0f / range_[pos];
    sum_x_[pos + 1] = sum_x_[pos] + static_cast<double>(p.x);
    sum_y_[pos + 1] = sum_y_[pos] + static_cast<double>(p.y);
    sum_z_[pos + 1] = sum_z_[pos] + static_cast<double>(p.z);
  }
}

// Neighbour runs, c1 (eq. 1), c2 (eq. 2) and the eq. 3 candidates of one ring bucket [begin, end).
void FeatureExtractor::score_run(std::uint32_t begin, std::uint32_t end) {
  for (std::uint32_t pos = begin; pos + 1 < end; ++pos) {
    const float dot =
        (x_[pos] * x_[pos + 1] + y_[pos] * y_[pos + 1] + z_[pos] * z_[pos + 1]) * inv_range_[pos] * inv_range_[pos + 1];
    ray_gap_chord2_[pos] = std::max(0.0f, 2.0f - 2.0f * dot);
  }
  ray_gap_chord2_[end - 1] = std::numeric_limits<float>::infinity();
  std::uint32_t run_start = begin;
  for (std::uint32_t pos = begin; pos < end; ++pos) {
    if (ray_gap_chord2_[pos] > gap_chord2_ || pos + 1 == end) {
      for (std::uint32_t q = run_start; q <= pos; ++q) {
        run_begin_[q] = run_start;
        run_end_[q] = pos + 1;
      }
      run_start = pos + 1;
    }
  }

  // Locals, not members, in the hot loop: the uint8 stores to candidate_ may alias anything, so
  // the compiler would otherwise reload every parameter and vector pointer per point.
  const auto k = static_cast<std::uint32_t>(params_.neighbours_per_side);
  const double inv_k = 1.0 / static_cast<double>(k), two_k = 2.0 * static_cast<double>(k);
  const double inv_two_k2 = 1.0 / (two_k * two_k);
  const double alpha_e2 = params_.alpha_edge * params_.alpha_edge,
               alpha_p2 = params_.alpha_planar * params_.alpha_planar;
  const double min_offset2 = params_.min_edge_offset_m * params_.min_edge_offset_m;
  const bool use_angle = params_.use_curve_angle;
  const double cos_be = cos_beta_edge_, cos_bp = cos_beta_planar_;
  const float *x = x_.data(), *y = y_.data(), *z = z_.data(), *range = range_.data();
  const double *sum_x = sum_x_.data(), *sum_y = sum_y_.data(), *sum_z = sum_z_.data();
  const std::uint32_t *run_b = run_begin_.data(), *run_e = run_end_.data();
  float* c1_out = c1_.data();
  std::uint8_t* cand = candidate_.data();
  for (std::uint32_t pos = begin; pos < end; ++pos) {
    if (pos < run_b[pos] + k || pos + k >= run_e[pos]) continue;  // neighbourhood cut by a gap or an end
    const double px = static_cast<double>(x[pos]), py = static_cast<double>(y[pos]), pz = static_cast<double>(z[pos]);
    // Sums over P_l = [pos-k, pos) and P_r = (pos, pos+k] from the prefix sums.
    const double lx = sum_x[pos] - sum_x[pos - k], ly = sum_y[pos] - sum_y[pos - k], lz = sum_z[pos] - sum_z[pos - k];
    const double rx = sum_x[pos + k + 1] - sum_x[pos + 1], ry = sum_y[pos + k + 1] - sum_y[pos + 1],
                 rz = sum_z[pos + k + 1] - sum_z[pos + 1];
    const double sx = lx + rx - two_k * px, sy = ly + ry - two_k * py, sz = lz + rz - two_k * pz;
    // Squared comparisons first: most points are neither candidate, and need no sqrt.
    const double offset2 = (sx * sx + sy * sy + sz * sz) * inv_two_k2;  // mean offset^2, m^2
    const double r = static_cast<double>(range[pos]), r2 = r * r;
    const bool edge_c1 = offset2 > alpha_e2 * r2 && offset2 > min_offset2;
    const bool planar_c1 = offset2 < alpha_p2 * r2;
    if (!edge_c1 && !planar_c1) continue;
    const double vlx = lx * inv_k - px, vly = ly * inv_k - py, vlz = lz * inv_k - pz;
    const double vrx = rx * inv_k - px, vry = ry * inv_k - py, vrz = rz * inv_k - pz;
    const double dot = vlx * vrx + vly * vry + vlz * vrz;
    const double nl2 = vlx * vlx + vly * vly + vlz * vlz, nr2 = vrx * vrx + vry * vry + vrz * vrz;
    // Coincident neighbours have no direction: no curve angle, so no class (guards c2 against 0/0).
    if (!(nl2 > 1e-12 && nr2 > 1e-12)) continue;
    c1_out[pos] = static_cast<float>(std::sqrt(offset2) / r);
    // c2 (eq. 2) is compared through its cosine (monotonic on [0, pi]): no acos/atan2 per point.
    const double cos_c2 = dot / std::sqrt(nl2 * nr2);
    if (edge_c1 && (!use_angle || cos_c2 > cos_be)) {
      cand[pos] = 1;
    } else if (planar_c1 && (!use_angle || cos_c2 < cos_bp)) {
      cand[pos] = 2;
    }
  }
}

// Eq. 4 on one ring bucket. A filtered point keeps serving as its neighbours' neighbour; it only
// stops being a feature candidate. Labels do not overwrite each other: outlier first, then depth
// discontinuity, then occluded.
void FeatureExtractor::filter_run(std::uint32_t begin, std::uint32_t end) {
  const auto k = static_cast<std::uint32_t>(params_.neighbours_per_side);
  const auto mark = [&](std::uint32_t pos, PointClass c) {
    if (label_[pos] == PointClass::kUnused) label_[pos] = c;
    candidate_[pos] = 0;
  };
  // Outlier (LOAM's "both neighbours far for this range": an isolated return, or a surface seen
  // so nearly along the beam that its returns spread by more than r1 * range).
  for (std::uint32_t pos = begin + 1; pos + 1 < end; ++pos) {
    if (run_begin_[pos] == pos || run_end_[pos] == pos + 1) continue;
    const float limit = static_cast<float>(params_.r1) * range_[pos];
    const float limit2 = limit * limit;
    if (distance2(x_, y_, z_, pos, pos - 1) > limit2 && distance2(x_, y_, z_, pos, pos + 1) > limit2) {
      mark(pos, PointClass::kOutlier);
    }
  }
  // Depth discontinuity between consecutive returns pos, pos + 1 of one run: the far side's
  // returns sit at the shadow boundary; their neighbourhood mixes the occluder with their own
  // surface, so c1 and c2 describe the jump, not a corner.
  for (std::uint32_t pos = begin; pos + 1 < end; ++pos) {
    if (run_end_[pos] == pos + 1) continue;  // a gap, not a neighbour
    if (std::fabs(range_[pos] - range_[pos + 1]) <= static_cast<float>(params_.gamma1_m)) continue;
    if (!(ray_gap_chord2_[pos] < theta1_chord2_)) continue;
    if (range_[pos] > range_[pos + 1]) {
      const std::uint32_t stop = pos >= run_begin_[pos] + k ? pos - k : run_begin_[pos];
      for (std::uint32_t q = pos + 1; q-- > stop;) mark(q, PointClass::kDepthDiscontinuity);
    } else {
      const std::uint32_t stop = std::min(pos + 1 + k, run_end_[pos] - 1);
      for (std::uint32_t q = pos + 1; q <= stop; ++q) mark(q, PointClass::kDepthDiscontinuity);
    }
  }
  // Occluded: returns missing inside the neighbourhood (consecutive rays more than theta2 apart).
  // wide_prefix_[q - begin] counts wide pairs (p, p + 1) with p < q.
  wide_prefix_.resize(end - begin + 1);
  wide_prefix_[0] = 0;
  for (std::uint32_t q = begin; q < end; ++q) {
    wide_prefix_[q - begin + 1] = wide_prefix_[q - begin] + (ray_gap_chord2_[q] > theta2_chord2_ ? 1u : 0u);
  }
  for (std::uint32_t pos = begin; pos < end; ++pos) {
    if (pos < run_begin_[pos] + k || pos + k >= run_end_[pos]) continue;  // never classified anyway
    if (wide_prefix_[pos + k - begin] != wide_prefix_[pos - k - begin]) mark(pos, PointClass::kOccluded);
  }
}

void FeatureExtractor::select_run(std::uint32_t begin, std::uint32_t end) {
  const auto sectors = static_cast<std::uint32_t>(params_.sectors_per_ring);
  const std::uint32_t n = end - begin;
  for (std::uint32_t s = 0; s < sectors; ++s) {
    const std::uint32_t sb = begin + static_cast<std::uint32_t>(static_cast<std::uint64_t>(n) * s / sectors);
    const std::uint32_t se = begin + static_cast<std::uint32_t>(static_cast<std::uint64_t>(n) * (s + 1) / sectors);
    pick_sector(sb, se, true);
    pick_sector(sb, se, false);
  }
}

void FeatureExtractor::pick_sector(std::uint32_t begin, std::uint32_t end, bool edges) {
  const std::uint8_t want = edges ? 1 : 2;
  // Key = c1's bits (a non-negative float orders like its bit pattern), inverted for edges so
  // the sharpest come first, then the position: one integer sort, ties broken by position.
  sector_keys_.clear();
  for (std::uint32_t pos = begin; pos < end; ++pos) {
    if (candidate_[pos] != want || label_[pos] != PointClass::kUnused) continue;
    std::uint32_t bits = 0;
    std::memcpy(&bits, &c1_[pos], sizeof bits);
    if (edges) bits = ~bits;
    sector_keys_.push_back((static_cast<std::uint64_t>(bits) << 32) | pos);
  }
  const int limit = edges ? params_.max_edges_per_sector : params_.max_planars_per_sector;
  const auto suppress =
      static_cast<std::uint32_t>(edges ? params_.edge_suppression_points : params_.planar_suppression_points);
  // Only the best limit * (2 suppress + 1) keys can be taken: each taken key blocks at most
  // 2 suppress others, so the picks are done before the scan passes that many keys.
  const std::uint64_t needed = static_cast<std::uint64_t>(limit) * (2u * suppress + 1u);
  if (needed < sector_keys_.size()) {
    const auto cut = sector_keys_.begin() + static_cast<std::ptrdiff_t>(needed);
    std::nth_element(sector_keys_.begin(), cut, sector_keys_.end());
    sector_keys_.erase(cut, sector_keys_.end());
  }
  std::sort(sector_keys_.begin(), sector_keys_.end());
  const std::uint8_t block_bit = edges ? 1 : 2;
  int taken = 0;
  for (const std::uint64_t key : sector_keys_) {
    if (taken >= limit) break;
    const auto pos = static_cast<std::uint32_t>(key & 0xFFFFFFFFu);
    if (blocked_[pos] & block_bit) continue;
    label_[pos] = edges ? PointClass::kEdge : PointClass::kPlanar;
    ++taken;
    const std::uint32_t lo = pos >= run_begin_[pos] + suppress ? pos - suppress : run_begin_[pos];
    const std::uint32_t hi = std::min(pos + suppress, run_end_[pos] - 1);
    for (std::uint32_t q = lo; q <= hi; ++q) blocked_[q] |= block_bit;
  }
}

}  // namespace armap::features
