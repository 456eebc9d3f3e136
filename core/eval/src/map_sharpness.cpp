#include "armap/eval/map_sharpness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>

namespace armap::eval {
namespace {

// Cell coordinates packed into one sortable key; 21 bits per axis with an offset, which at the
// smallest useful radius (1 cm) still spans +-10 km.
constexpr std::int64_t kAxisBits = 21;
constexpr std::int64_t kAxisOffset = std::int64_t{1} << (kAxisBits - 1);
constexpr std::int64_t kAxisMax = (std::int64_t{1} << kAxisBits) - 1;

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (static_cast<std::uint64_t>(x) << (2 * kAxisBits)) | (static_cast<std::uint64_t>(y) << kAxisBits) |
         static_cast<std::uint64_t>(z);
}

struct Grid {
  double inv_cell = 0;
  std::vector<std::uint64_t> cell_keys;   // sorted, unique
  std::vector<std::uint32_t> cell_begin;  // into order, size cell_keys.size() + 1
  std::vector<std::uint32_t> order;       // point indices, by cell, input order within a cell
  std::vector<std::int64_t> cx, cy, cz;   // per point, its cell coordinates (offset)
};

bool cell_of(const Eigen::Vector3f& p, double inv_cell, std::int64_t& x, std::int64_t& y, std::int64_t& z) {
  const double fx = std::floor(static_cast<double>(p.x()) * inv_cell) + static_cast<double>(kAxisOffset);
  const double fy = std::floor(static_cast<double>(p.y()) * inv_cell) + static_cast<double>(kAxisOffset);
  const double fz = std::floor(static_cast<double>(p.z()) * inv_cell) + static_cast<double>(kAxisOffset);
  const double hi = static_cast<double>(kAxisMax - 1);
  if (!(fx >= 1 && fx <= hi && fy >= 1 && fy <= hi && fz >= 1 && fz <= hi)) return false;
  x = static_cast<std::int64_t>(fx);
  y = static_cast<std::int64_t>(fy);
  z = static_cast<std::int64_t>(fz);
  return true;
}

Grid build_grid(std::span<const Eigen::Vector3f> points, double cell_m, std::vector<std::uint32_t>& usable) {
  Grid g;
  g.inv_cell = 1.0 / cell_m;
  g.cx.assign(points.size(), 0);
  g.cy.assign(points.size(), 0);
  g.cz.assign(points.size(), 0);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) continue;
    std::int64_t x = 0, y = 0, z = 0;
    if (!cell_of(p, g.inv_cell, x, y, z)) continue;
    g.cx[i] = x;
    g.cy[i] = y;
    g.cz[i] = z;
    keyed.emplace_back(pack(x, y, z), static_cast<std::uint32_t>(i));
    usable.push_back(static_cast<std::uint32_t>(i));
  }
  // (key, index) pairs are unique, so this order is total: equal keys keep input order.
  std::sort(keyed.begin(), keyed.end());
  g.order.reserve(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      g.cell_keys.push_back(keyed[i].first);
      g.cell_begin.push_back(static_cast<std::uint32_t>(i));
    }
    g.order.push_back(keyed[i].second);
  }
  g.cell_begin.push_back(static_cast<std::uint32_t>(keyed.size()));
  return g;
}

struct CellRange {
  std::uint32_t begin, end;
};

double percentile_sorted(const std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

void check(const SharpnessParams& p) {
  if (!std::isfinite(p.radius_m) || p.radius_m <= 0) throw std::invalid_argument("map_sharpness: radius_m must be > 0");
  if (p.radius_m < 0.01) throw std::invalid_argument("map_sharpness: radius_m below 1 cm");
  if (p.min_neighbours < 3) throw std::invalid_argument("map_sharpness: min_neighbours must be >= 3");
  if (!(p.min_spread_fraction >= 0 && p.min_spread_fraction < 1)) {
    throw std::invalid_argument("map_sharpness: min_spread_fraction must be in [0, 1)");
  }
  if (p.max_queries == 0 || p.max_candidates == 0) {
    throw std::invalid_argument("map_sharpness: max_queries and max_candidates must be > 0");
  }
}

}  // namespace

SharpnessResult map_sharpness(std::span<const Eigen::Vector3f> points, const SharpnessParams& params) {
  check(params);
  if (points.size() >= std::size_t{0xFFFFFFFFu}) throw std::invalid_argument("map_sharpness: too many points");
  SharpnessResult r;
  std::vector<std::uint32_t> usable;
  usable.reserve(points.size());
  const Grid g = build_grid(points, params.radius_m, usable);
  r.points = usable.size();
  if (usable.empty()) return r;

  const std::size_t stride = (usable.size() + params.max_queries - 1) / params.max_queries;
  const double r2 = params.radius_m * params.radius_m;
  const double min_spread2 = std::pow(params.min_spread_fraction * params.radius_m, 2);
  std::vector<double> residuals;
  residuals.reserve(usable.size() / stride + 1);
  CellRange cells[27];
  for (std::size_t qi = 0; qi < usable.size(); qi += stride) {
    ++r.queries;
    const std::uint32_t index = usable[qi];
    const Eigen::Vector3d q = points[index].cast<double>();
    int n_cells = 0;
    std::size_t candidates = 0;
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const std::uint64_t key = pack(g.cx[index] + dx, g.cy[index] + dy, g.cz[index] + dz);
          const auto it = std::lower_bound(g.cell_keys.begin(), g.cell_keys.end(), key);
          if (it == g.cell_keys.end() || *it != key) continue;
          const auto c = static_cast<std::size_t>(it - g.cell_keys.begin());
          cells[n_cells++] = {g.cell_begin[c], g.cell_begin[c + 1]};
          candidates += g.cell_begin[c + 1] - g.cell_begin[c];
        }
      }
    }
    const std::size_t step = std::max<std::size_t>(1, candidates / params.max_candidates);
    // Moments about the query point (small numbers, so float input keeps its precision).
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int n = 0;
    for (int c = 0; c < n_cells; ++c) {
      for (std::uint32_t k = cells[c].begin; k < cells[c].end; k += static_cast<std::uint32_t>(step)) {
        const std::uint32_t j = g.order[k];
        if (j == index) continue;
        const Eigen::Vector3d d = points[j].cast<double>() - q;
        if (d.squaredNorm() > r2) continue;
        sum += d;
        outer += d * d.transpose();
        ++n;
      }
    }
    if (n < params.min_neighbours) continue;
    const Eigen::Vector3d mean = sum / n;
    const Eigen::Matrix3d cov = outer / n - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov);
    if (eig.eigenvalues()(1) < min_spread2) continue;  // a line, not a plane
    const Eigen::Vector3d normal = eig.eigenvectors().col(0);
    // The query sits at the origin of these coordinates; the plane passes through the mean.
    const double distance = std::abs(normal.dot(mean));
    if (!std::isfinite(distance)) continue;
    residuals.push_back(distance);
  }
  r.planes = residuals.size();
  if (residuals.empty()) return r;
  double s = 0, s2 = 0;
  for (double d : residuals) {
    s += d;
    s2 += d * d;
  }
  r.mean_m = s / static_cast<double>(residuals.size());
  r.rms_m = std::sqrt(s2 / static_cast<double>(residuals.size()));
  std::sort(residuals.begin(), residuals.end());
  r.median_m = percentile_sorted(residuals, 0.5);
  r.p90_m = percentile_sorted(residuals, 0.9);
  return r;
}

}  // namespace armap::eval
