// MeshBuilder::add_wall: a polyline wall with mitred joints (no faces hidden inside the joint)
// and door/window openings cut through it.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesh_builder.hpp"

namespace armap::sim {
namespace {

Eigen::Vector3d at_z(const Eigen::Vector2d& xy, double z) { return {xy.x(), xy.y(), z}; }
Eigen::Vector2d left_of(const Eigen::Vector2d& d) { return {-d.y(), d.x()}; }

// Offset corner at joint P between a segment with direction a and one with direction b, on the
// side of the left normals scaled by half_t (negative half_t: the right side).
Eigen::Vector2d mitre(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half_t) {
  const Eigen::Vector2d na = left_of(a), nb = left_of(b);
  const double c = 1.0 + na.dot(nb);
  if (c < 0.05) throw std::invalid_argument("wall turns back on itself (joint sharper than ~18 deg)");
  return p + half_t * (na + nb) / c;
}

struct Interval {
  double lo, hi;
};

}  // namespace

void MeshBuilder::add_wall(const WallSpec& wall, std::uint16_t material) {
  const std::size_t n_pts = wall.points.size();
  if (n_pts < 2) throw std::invalid_argument("a wall needs at least 2 points");
  const std::size_t n_seg = wall.closed ? n_pts : n_pts - 1;
  const double half_t = 0.5 * wall.thickness_m;
  const double z0 = wall.base_z_m, z1 = wall.base_z_m + wall.height_m;

  std::vector<Eigen::Vector2d> dir(n_seg);
  std::vector<double> length(n_seg);
  for (std::size_t k = 0; k < n_seg; ++k) {
    const Eigen::Vector2d d = wall.points[(k + 1) % n_pts] - wall.points[k];
    length[k] = d.norm();
    if (length[k] < 1e-6) throw std::invalid_argument("wall segment " + std::to_string(k) + " has zero length");
    dir[k] = d / length[k];
  }
  for (const auto& o : wall.openings) {
    if (o.segment < 0 || static_cast<std::size_t>(o.segment) >= n_seg)
      throw std::invalid_argument("opening on segment " + std::to_string(o.segment) + ", the wall has " +
                                  std::to_string(n_seg));
    if (!(o.to_m > o.from_m) || !(o.top_m > o.bottom_m) || o.bottom_m < 0.0)
      throw std::invalid_argument("opening with an empty or negative extent");
  }

  for (std::size_t k = 0; k < n_seg; ++k) {
    const Eigen::Vector2d p0 = wall.points[k];
    const Eigen::Vector2d d = dir[k], n = left_of(d);
    const bool has_prev = wall.closed || k > 0;
    const bool has_next = wall.closed || k + 1 < n_seg;
    // Corners of the segment's footprint: left/right at start/end (mitred at joints).
    const Eigen::Vector2d p1 = p0 + length[k] * d;
    const Eigen::Vector2d l0 = has_prev ? mitre(p0, dir[(k + n_seg - 1) % n_seg], d, half_t) : p0 + half_t * n;
    const Eigen::Vector2d r0 = has_prev ? mitre(p0, dir[(k + n_seg - 1) % n_seg], d, -half_t) : p0 - half_t * n;
    const Eigen::Vector2d l1 = has_next ? mitre(p1, d, dir[(k + 1) % n_seg], half_t) : p1 + half_t * n;
    const Eigen::Vector2d r1 = has_next ? mitre(p1, d, dir[(k + 1) % n_seg], -half_t) : p1 - half_t * n;
    const double min_s = std::max((l0 - p0).dot(d), (r0 - p0).dot(d));
    const double max_s = std::min((l1 - p0).dot(d), (r1 - p0).dot(d));

    std::vector<WallOpening> openings;
    for (const auto& o : wall.openings)
      if (static_cast<std::size_t>(o.segment) == k) openings.push_back(o);
    std::sort(openings.begin(), openings.end(),
              [](const WallOpening& a, const WallOpening& b) { return a.from_m < b.from_m; });
    for (std::size_t i = 0; i < openings.size(); ++i) {
      const auto& o = openings[i];
      if (o.from_m < min_s + 0.01 || o.to_m > max_s - 0.01)
        throw std::invalid_argument("opening [" + std::to_string(o.from_m) + ", " + std::to_string(o.to_m) +
                                    "] m does not fit segment " + std::to_string(k) + " (free part [" +
                                    std::to_string(min_s) + ", " + std::to_string(max_s) + "] m)");
      if (i > 0 && o.from_m < openings[i - 1].to_m + 0.01)
        throw std::invalid_argument("openings overlap on segment " + std::to_string(k));
    }
    auto solid_z = [&](const WallOpening* o) {
      std::vector<Interval> z;
      if (o == nullptr) {
        z.push_back({z0, z1});
        return z;
      }
      if (o->bottom_m > 0.0) z.push_back({z0, z0 + o->bottom_m});
      if (z0 + o->top_m < z1) z.push_back({z0 + o->top_m, z1});
      return z;
    };

    // Columns along the segment: solid pieces and openings alternate. Each column has the
    // along-range on both faces; the first and last follow the mitred corners.
    struct Column {
      double left_lo, left_hi, right_lo, right_hi;
      const WallOpening* opening;
    };
    std::vector<Column> columns;
    double cursor_l = (l0 - p0).dot(d), cursor_r = (r0 - p0).dot(d);
    for (const auto& o : openings) {
      columns.push_back({cursor_l, o.from_m, cursor_r, o.from_m, nullptr});
      columns.push_back({o.from_m, o.to_m, o.from_m, o.to_m, &o});
      cursor_l = cursor_r = o.to_m;
    }
    columns.push_back({cursor_l, (l1 - p0).dot(d), cursor_r, (r1 - p0).dot(d), nullptr});

    auto left_pt = [&](double s, double z) { return at_z(p0 + s * d + half_t * n, z); };
    auto right_pt = [&](double s, double z) { return at_z(p0 + s * d - half_t * n, z); };
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const Column& col = columns[c];
      for (const Interval& z : solid_z(col.opening)) {
        // Left face (normal +n) and right face (normal -n), counter-clockwise seen from outside.
        add_quad(left_pt(col.left_hi, z.lo), left_pt(col.left_lo, z.lo), left_pt(col.left_lo, z.hi),
                 left_pt(col.left_hi, z.hi), material);
        add_quad(right_pt(col.right_lo, z.lo), right_pt(col.right_hi, z.lo), right_pt(col.right_hi, z.hi),
                 right_pt(col.right_lo, z.hi), material);
        // Top and bottom of the solid piece.
        const Eigen::Vector2d a = p0 + col.right_lo * d - half_t * n, b = p0 + col.right_hi * d - half_t * n;
        const Eigen::Vector2d e = p0 + col.left_hi * d + half_t * n, f = p0 + col.left_lo * d + half_t * n;
        add_quad(at_z(a, z.hi), at_z(b, z.hi), at_z(e, z.hi), at_z(f, z.hi), material);
        add_quad(at_z(a, z.lo), at_z(f, z.lo), at_z(e, z.lo), at_z(b, z.lo), material);
        add_prism_occluder({a, b, e, f}, z.lo, z.hi);
      }
      if (col.opening != nullptr) {
        // Reveals: the faces of the neighbouring solid columns that look into the opening, over
        // the height the opening leaves free.
        const double lo = z0 + col.opening->bottom_m, hi = std::min(z0 + col.opening->top_m, z1);
        const double s_a = col.opening->from_m, s_b = col.opening->to_m;
        add_quad(right_pt(s_a, lo), left_pt(s_a, lo), left_pt(s_a, hi), right_pt(s_a, hi), material);
        add_quad(left_pt(s_b, lo), right_pt(s_b, lo), right_pt(s_b, hi), left_pt(s_b, hi), material);
      }
    }
    // End caps where the polyline ends.
    if (!has_prev) add_quad(at_z(l0, z0), at_z(r0, z0), at_z(r0, z1), at_z(l0, z1), material);
    if (!has_next) add_quad(at_z(r1, z0), at_z(l1, z0), at_z(l1, z1), at_z(r1, z1), material);
  }
}

}  // namespace armap::sim
