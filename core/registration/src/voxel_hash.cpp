#include "armap/registration/voxel_hash.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <stdexcept>
#include <tuple>

namespace armap::registration {
namespace {

// Queries never ask for more neighbours than this (LOAM uses 5); it keeps the candidate list on the stack.
constexpr int kMaxNeighbours = 64;
// A ball of radius <= 2 cells around a point of the home cell lies within +-2 cells of it.
constexpr int kReachCells = 2;
constexpr std::size_t kInitialSlots = 1024;
constexpr std::size_t kMaxCellPoints = 1000;  // VoxelHashParams::max_points_per_cell limit

bool usable(const Eigen::Vector3f& p) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() < VoxelHash::kMaxAbsCoordinateM;
}

// Distance from q to the interval [lo, lo + size] along one axis.
float axis_gap(float q, float lo, float size) {
  if (q < lo) return lo - q;
  if (q > lo + size) return q - (lo + size);
  return 0.0f;
}

}  // namespace

VoxelHash::VoxelHash(const VoxelHashParams& params) : params_(params) {
  if (!(params.cell_size_m >= 0.05 && params.cell_size_m <= 100.0)) {
    throw std::invalid_argument("VoxelHash: cell_size_m must be in [0.05, 100] m");
  }
  if (!(params.min_point_spacing_m >= 0.0 && params.min_point_spacing_m <= params.cell_size_m)) {
    throw std::invalid_argument("VoxelHash: min_point_spacing_m must be in [0, cell_size_m]");
  }
  if (params.max_points_per_cell < 1 || static_cast<std::size_t>(params.max_points_per_cell) > kMaxCellPoints) {
    throw std::invalid_argument("VoxelHash: max_points_per_cell must be in [1, 1000]");
  }
  cell_f_ = static_cast<float>(params.cell_size_m);
  inv_cell_ = 1.0f / cell_f_;
  const auto spacing = static_cast<float>(params.min_point_spacing_m);
  min_spacing_sq_ = spacing * spacing;
  cap_ = static_cast<std::size_t>(params.max_points_per_cell);
  slots_.assign(kInitialSlots, Slot{{0, 0, 0}, -1});
  mask_ = kInitialSlots - 1;

  for (int dx = -kReachCells; dx <= kReachCells; ++dx) {
    for (int dy = -kReachCells; dy <= kReachCells; ++dy) {
      for (int dz = -kReachCells; dz <= kReachCells; ++dz) {
        auto beyond = [](int d) { return static_cast<float>(std::max(std::abs(d) - 1, 0)); };
        const float lb =
            cell_f_ * std::sqrt(beyond(dx) * beyond(dx) + beyond(dy) * beyond(dy) + beyond(dz) * beyond(dz));
        offsets_.push_back({dx, dy, dz, lb});
      }
    }
  }
  // Home cell first, then by bound and closeness; the full tie-break makes the order (and so equal-
  // distance answers) independent of the sort implementation.
  std::sort(offsets_.begin(), offsets_.end(), [](const Offset& a, const Offset& b) {
    const int la = std::abs(a.dx) + std::abs(a.dy) + std::abs(a.dz);
    const int lb = std::abs(b.dx) + std::abs(b.dy) + std::abs(b.dz);
    return std::tie(a.lower_bound_m, la, a.dx, a.dy, a.dz) < std::tie(b.lower_bound_m, lb, b.dx, b.dy, b.dz);
  });
}

VoxelHash::Key VoxelHash::key_of(const Eigen::Vector3f& p) const {
  return {static_cast<std::int32_t>(std::floor(p.x() * inv_cell_)),
          static_cast<std::int32_t>(std::floor(p.y() * inv_cell_)),
          static_cast<std::int32_t>(std::floor(p.z() * inv_cell_))};
}

std::size_t VoxelHash::slot_of(const Key& k) const {
  // The spatial hash of Teschner et al. 2003 (KISS-ICP's), spread over the table by a Fibonacci multiply.
  const std::uint32_t h = static_cast<std::uint32_t>(k.x) * 73856093u ^ static_cast<std::uint32_t>(k.y) * 19349669u ^
                          static_cast<std::uint32_t>(k.z) * 83492791u;
  const std::uint64_t m = static_cast<std::uint64_t>(h) * 0x9E3779B97F4A7C15ull;
  return static_cast<std::size_t>(m ^ (m >> 32)) & mask_;
}

std::int32_t VoxelHash::find(const Key& k) const {
  for (std::size_t i = slot_of(k);; i = (i + 1) & mask_) {
    const Slot& s = slots_[i];
    if (s.cell < 0) return -1;
    if (s.key == k) return s.cell;
  }
}

std::int32_t VoxelHash::find_or_add(const Key& k) {
  if (2 * (live_cells_ + 1) > slots_.size()) grow_table();
  std::size_t i = slot_of(k);
  for (;; i = (i + 1) & mask_) {
    if (slots_[i].cell < 0) break;
    if (slots_[i].key == k) return slots_[i].cell;
  }
  std::int32_t cell;
  if (!free_cells_.empty()) {
    cell = free_cells_.back();
    free_cells_.pop_back();
  } else {
    cell = static_cast<std::int32_t>(cells_.size());
    cells_.push_back({});
    for (std::vector<float>* a : {&xs_, &ys_, &zs_, &vxs_, &vys_, &vzs_}) a->resize(a->size() + cap_);
  }
  cells_[static_cast<std::size_t>(cell)] = {k, 0};
  slots_[i] = {k, cell};
  ++live_cells_;
  return cell;
}

void VoxelHash::erase_slot(std::size_t hole) {
  // Backward-shift deletion keeps every probe chain unbroken without tombstones.
  slots_[hole].cell = -1;
  for (std::size_t j = (hole + 1) & mask_; slots_[j].cell >= 0; j = (j + 1) & mask_) {
    const std::size_t home = slot_of(slots_[j].key);
    // The entry at j may fill the hole unless its home lies cyclically within (hole, j].
    const bool stays = hole <= j ? (home > hole && home <= j) : (home > hole || home <= j);
    if (stays) continue;
    slots_[hole] = slots_[j];
    slots_[j].cell = -1;
    hole = j;
  }
}

void VoxelHash::grow_table() {
  std::vector<Slot> old(2 * slots_.size(), Slot{{0, 0, 0}, -1});
  old.swap(slots_);
  mask_ = slots_.size() - 1;
  for (const Slot& s : old) {
    if (s.cell < 0) continue;
    std::size_t i = slot_of(s.key);
    while (slots_[i].cell >= 0) i = (i + 1) & mask_;
    slots_[i] = s;
  }
}

std::size_t VoxelHash::insert(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> views) {
  if (!views.empty() && views.size() != points.size()) {
    throw std::invalid_argument("VoxelHash::insert: " + std::to_string(views.size()) + " views for " +
                                std::to_string(points.size()) + " points");
  }
  std::size_t stored = 0;
  for (std::size_t n = 0; n < points.size(); ++n) {
    const Eigen::Vector3f& p = points[n];
    if (!usable(p)) continue;
    const Eigen::Vector3f u = views.empty() || !views[n].allFinite() ? Eigen::Vector3f::Zero() : views[n];
    const std::int32_t cell = find_or_add(key_of(p));
    Cell& c = cells_[static_cast<std::size_t>(cell)];
    const auto count = static_cast<std::size_t>(c.count);
    if (count >= cap_) continue;
    const std::size_t base = base_of(cell);
    const float* xs = xs_.data() + base;
    const float* ys = ys_.data() + base;
    const float* zs = zs_.data() + base;
    const float* vxs = vxs_.data() + base;
    const float* vys = vys_.data() + base;
    const float* vzs = vzs_.data() + base;
    // One point per min_point_spacing_m neighbourhood: the map keeps the first observation, so
    // re-observing a surface every scan does not grow the map (the walk's memory bound). Only a
    // point seen from the same side crowds: the far face of a 15 cm wall must get in.
    int crowded = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const float dx = xs[i] - p.x(), dy = ys[i] - p.y(), dz = zs[i] - p.z();
      const float facing = vxs[i] * u.x() + vys[i] * u.y() + vzs[i] * u.z();
      crowded |= (dx * dx + dy * dy + dz * dz < min_spacing_sq_ && facing >= 0.0f) ? 1 : 0;
    }
    if (crowded != 0) continue;
    xs_[base + count] = p.x();
    ys_[base + count] = p.y();
    zs_[base + count] = p.z();
    vxs_[base + count] = u.x();
    vys_[base + count] = u.y();
    vzs_[base + count] = u.z();
    ++c.count;
    ++stored;
  }
  point_count_ += stored;
  return stored;
}

void VoxelHash::crop(const Eigen::Vector3d& center, double radius_m) {
  if (!center.allFinite() || !(radius_m >= 0.0)) {
    throw std::invalid_argument("VoxelHash::crop: centre must be finite and radius >= 0");
  }
  const double s = params_.cell_size_m;
  const double r_sq = radius_m * radius_m;
  for (std::size_t cell = 0; cell < cells_.size(); ++cell) {
    Cell& c = cells_[cell];
    if (c.count < 0) continue;
    const Eigen::Vector3d centre((c.key.x + 0.5) * s, (c.key.y + 0.5) * s, (c.key.z + 0.5) * s);
    if ((centre - center).squaredNorm() <= r_sq) continue;
    std::size_t i = slot_of(c.key);
    while (slots_[i].cell != static_cast<std::int32_t>(cell)) i = (i + 1) & mask_;
    erase_slot(i);
    point_count_ -= static_cast<std::size_t>(c.count);
    c.count = -1;
    free_cells_.push_back(static_cast<std::int32_t>(cell));
    --live_cells_;
  }
}

void VoxelHash::clear() {
  std::fill(slots_.begin(), slots_.end(), Slot{{0, 0, 0}, -1});
  cells_.clear();
  for (std::vector<float>* a : {&xs_, &ys_, &zs_, &vxs_, &vys_, &vzs_}) a->clear();
  free_cells_.clear();
  live_cells_ = 0;
  point_count_ = 0;
}

int VoxelHash::nearest(const Eigen::Vector3f& q, int k, float max_dist_m, Eigen::Vector3f* out,
                       const Eigen::Vector3f* view, Eigen::Vector3f* out_views) const {
  k = std::min(k, kMaxNeighbours);
  if (k <= 0 || live_cells_ == 0 || !usable(q) || !(max_dist_m > 0.0f)) return 0;
  const float radius = std::min(max_dist_m, static_cast<float>(kReachCells) * cell_f_);
  std::array<float, kMaxNeighbours> best_d2;
  std::array<std::size_t, kMaxNeighbours> best_i;  // index into xs_, ys_, zs_
  std::array<float, kMaxCellPoints> d2s;
  int found = 0;
  float bound_d2 = radius * radius;
  const Key home = key_of(q);
  // Squared gap from q to the cells at offset -2..2 along each axis, once per query: the cell loop
  // below then costs three loads per neighbour instead of three branches.
  constexpr int kSpan = 2 * kReachCells + 1;
  std::array<float, kSpan> gap_x, gap_y, gap_z;
  for (int d = -kReachCells; d <= kReachCells; ++d) {
    const auto i = static_cast<std::size_t>(d + kReachCells);
    const float gx = axis_gap(q.x(), static_cast<float>(home.x + d) * cell_f_, cell_f_);
    const float gy = axis_gap(q.y(), static_cast<float>(home.y + d) * cell_f_, cell_f_);
    const float gz = axis_gap(q.z(), static_cast<float>(home.z + d) * cell_f_, cell_f_);
    gap_x[i] = gx * gx;
    gap_y[i] = gy * gy;
    gap_z[i] = gz * gz;
  }
  for (const Offset& o : offsets_) {
    if (o.lower_bound_m * o.lower_bound_m > bound_d2) break;  // sorted: no later cell can do better
    const float g2 = gap_x[static_cast<std::size_t>(o.dx + kReachCells)] +
                     gap_y[static_cast<std::size_t>(o.dy + kReachCells)] +
                     gap_z[static_cast<std::size_t>(o.dz + kReachCells)];
    if (g2 > bound_d2) continue;
    const Key key{home.x + o.dx, home.y + o.dy, home.z + o.dz};
    const std::int32_t cell = find(key);
    if (cell < 0) continue;
    const std::size_t base = base_of(cell);
    const auto count = static_cast<std::size_t>(cells_[static_cast<std::size_t>(cell)].count);
    const float* xs = xs_.data() + base;
    const float* ys = ys_.data() + base;
    const float* zs = zs_.data() + base;
    for (std::size_t j = 0; j < count; ++j) {  // vectorised: no branch, no dependency between j
      const float dx = xs[j] - q.x(), dy = ys[j] - q.y(), dz = zs[j] - q.z();
      d2s[j] = dx * dx + dy * dy + dz * dz;
    }
    if (view != nullptr) {  // seen from the other side: not a candidate
      const float* vxs = vxs_.data() + base;
      const float* vys = vys_.data() + base;
      const float* vzs = vzs_.data() + base;
      for (std::size_t j = 0; j < count; ++j) {
        const float facing = vxs[j] * view->x() + vys[j] * view->y() + vzs[j] * view->z();
        d2s[j] = facing < 0.0f ? std::numeric_limits<float>::infinity() : d2s[j];
      }
    }
    for (std::size_t j = 0; j < count; ++j) {
      const float d2 = d2s[j];
      if (d2 > bound_d2) continue;
      if (found == k && d2 >= best_d2[static_cast<std::size_t>(k - 1)]) continue;
      // Insertion into the sorted list; equal distances keep the earlier point first.
      int pos = found < k ? found : k - 1;
      while (pos > 0 && best_d2[static_cast<std::size_t>(pos - 1)] > d2) {
        best_d2[static_cast<std::size_t>(pos)] = best_d2[static_cast<std::size_t>(pos - 1)];
        best_i[static_cast<std::size_t>(pos)] = best_i[static_cast<std::size_t>(pos - 1)];
        --pos;
      }
      best_d2[static_cast<std::size_t>(pos)] = d2;
      best_i[static_cast<std::size_t>(pos)] = base + j;
      if (found < k) ++found;
      if (found == k) bound_d2 = std::min(bound_d2, best_d2[static_cast<std::size_t>(k - 1)]);
    }
  }
  for (int i = 0; i < found; ++i) {
    const std::size_t idx = best_i[static_cast<std::size_t>(i)];
    out[i] = Eigen::Vector3f(xs_[idx], ys_[idx], zs_[idx]);
    if (out_views != nullptr) out_views[i] = Eigen::Vector3f(vxs_[idx], vys_[idx], vzs_[idx]);
  }
  return found;
}

std::size_t VoxelHash::memory_bytes() const {
  return slots_.capacity() * sizeof(Slot) + cells_.capacity() * sizeof(Cell) +
         (xs_.capacity() + ys_.capacity() + zs_.capacity() + vxs_.capacity() + vys_.capacity() + vzs_.capacity()) *
             sizeof(float) +
         free_cells_.capacity() * sizeof(std::int32_t) + offsets_.capacity() * sizeof(Offset);
}

}  // namespace armap::registration
