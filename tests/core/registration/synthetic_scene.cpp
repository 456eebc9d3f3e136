#include "synthetic_scene.hpp"

#include <random>

namespace armap::registration::testing {
namespace {

using Eigen::Vector3d;

// Samples the rectangle origin + a*u + b*v, a in [0, lu], b in [0, lv] on a grid.
void add_rect(std::vector<Eigen::Vector3f>& out, const Vector3d& origin, const Vector3d& u, const Vector3d& v,
              double lu, double lv, double spacing, double phase) {
  for (double a = phase * spacing; a <= lu; a += spacing) {
    for (double b = phase * spacing; b <= lv; b += spacing) out.push_back((origin + a * u + b * v).cast<float>());
  }
}

void add_segment(std::vector<Eigen::Vector3f>& out, const Vector3d& from, const Vector3d& to, double spacing,
                 double phase) {
  const double len = (to - from).norm();
  const Vector3d dir = (to - from) / len;
  for (double a = phase * spacing; a <= len; a += spacing) out.push_back((from + a * dir).cast<float>());
}

// Five faces (no bottom) and the eight edges of an upright box seen from above and around.
void add_box(FeatureScene& s, const Vector3d& lo, const Vector3d& size, double spacing, double phase) {
  const Vector3d X = Vector3d::UnitX(), Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  const double sx = size.x(), sy = size.y(), sz = size.z();
  add_rect(s.planars_map, lo, X, Z, sx, sz, spacing, phase);
  add_rect(s.planars_map, lo + sy * Y, X, Z, sx, sz, spacing, phase);
  add_rect(s.planars_map, lo, Y, Z, sy, sz, spacing, phase);
  add_rect(s.planars_map, lo + sx * X, Y, Z, sy, sz, spacing, phase);
  add_rect(s.planars_map, lo + sz * Z, X, Y, sx, sy, spacing, phase);
  const double es = 0.5 * spacing;
  for (const Vector3d& c : {lo, Vector3d(lo + sx * X), Vector3d(lo + sy * Y), Vector3d(lo + sx * X + sy * Y)}) {
    add_segment(s.edges_map, c, c + sz * Z, es, phase);
  }
  const Vector3d top = lo + sz * Z;
  add_segment(s.edges_map, top, top + sx * X, es, phase);
  add_segment(s.edges_map, top + sy * Y, top + sy * Y + sx * X, es, phase);
  add_segment(s.edges_map, top, top + sy * Y, es, phase);
  add_segment(s.edges_map, top + sx * X, top + sx * X + sy * Y, es, phase);
}

// The room's six faces and twelve edges; lo is the floor corner.
void add_room(FeatureScene& s, const Vector3d& lo, const Vector3d& size, double spacing, double phase) {
  const Vector3d X = Vector3d::UnitX(), Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  const double sx = size.x(), sy = size.y(), sz = size.z();
  add_rect(s.planars_map, lo, X, Y, sx, sy, spacing, phase);
  add_rect(s.planars_map, lo + sz * Z, X, Y, sx, sy, spacing, phase);
  add_rect(s.planars_map, lo, X, Z, sx, sz, spacing, phase);
  add_rect(s.planars_map, lo + sy * Y, X, Z, sx, sz, spacing, phase);
  add_rect(s.planars_map, lo, Y, Z, sy, sz, spacing, phase);
  add_rect(s.planars_map, lo + sx * X, Y, Z, sy, sz, spacing, phase);
  const double es = 0.5 * spacing;
  for (double z : {0.0, sz}) {
    const Vector3d b = lo + z * Z;
    add_segment(s.edges_map, b, b + sx * X, es, phase);
    add_segment(s.edges_map, b + sy * Y, b + sy * Y + sx * X, es, phase);
    add_segment(s.edges_map, b, b + sy * Y, es, phase);
    add_segment(s.edges_map, b + sx * X, b + sx * X + sy * Y, es, phase);
  }
  for (const Vector3d& c : {lo, Vector3d(lo + sx * X), Vector3d(lo + sy * Y), Vector3d(lo + sx * X + sy * Y)}) {
    add_segment(s.edges_map, c, c + sz * Z, es, phase);
  }
}

void add_furnished_room(FeatureScene& s, const Vector3d& lo, double spacing, double phase) {
  add_room(s, lo, Vector3d(12.0, 8.0, 3.0), spacing, phase);
  add_box(s, lo + Vector3d(7.0, 2.0, 0.0), Vector3d(1.5, 1.0, 1.2), spacing, phase);
  add_box(s, lo + Vector3d(3.0, 5.5, 0.0), Vector3d(0.6, 0.6, 2.0), spacing, phase);
}

}  // namespace

FeatureScene make_room_with_box(double spacing_m, double phase) {
  FeatureScene s;
  add_furnished_room(s, Vector3d(-6.0, -4.0, 0.0), spacing_m, phase);
  return s;
}

FeatureScene make_corridor(double length_m, double spacing_m, double phase) {
  FeatureScene s;
  const Vector3d X = Vector3d::UnitX(), Y = Vector3d::UnitY(), Z = Vector3d::UnitZ();
  const Vector3d lo(-0.5 * length_m, -1.0, 0.0);
  add_rect(s.planars_map, lo, X, Y, length_m, 2.0, spacing_m, phase);
  add_rect(s.planars_map, lo + 2.5 * Z, X, Y, length_m, 2.0, spacing_m, phase);
  add_rect(s.planars_map, lo, X, Z, length_m, 2.5, spacing_m, phase);
  add_rect(s.planars_map, lo + 2.0 * Y, X, Z, length_m, 2.5, spacing_m, phase);
  return s;
}

FeatureScene make_long_building(double length_m, double spacing_m, double phase) {
  FeatureScene s;
  for (double x = 0.0; x < length_m; x += 14.0) add_furnished_room(s, Vector3d(x, -4.0, 0.0), spacing_m, phase);
  return s;
}

FeatureScene observe(const FeatureScene& scene, const Pose3d& T_map_base, double range_m, double noise_sigma_m,
                     int stride, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma_m > 0.0 ? noise_sigma_m : 1.0);
  const Pose3d T_base_map = T_map_base.inverse();
  auto take = [&](const std::vector<Eigen::Vector3f>& in, std::vector<Eigen::Vector3f>& out) {
    for (std::size_t i = 0; i < in.size(); i += static_cast<std::size_t>(stride)) {
      Vector3d p = T_base_map * in[i].cast<double>();
      if (p.norm() > range_m) continue;
      if (noise_sigma_m > 0.0) p += Vector3d(noise(rng), noise(rng), noise(rng));
      out.push_back(p.cast<float>());
    }
  };
  FeatureScene s;
  take(scene.edges_map, s.edges_map);
  take(scene.planars_map, s.planars_map);
  return s;
}

void add_outliers(std::vector<Eigen::Vector3f>& points, double fraction, double extent_m, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-extent_m, extent_m);
  const auto n = static_cast<std::size_t>(fraction * static_cast<double>(points.size()));
  // Every k-th point is replaced so the outliers are spread over the whole scan.
  const double step = static_cast<double>(points.size()) / static_cast<double>(std::max<std::size_t>(n, 1));
  for (std::size_t j = 0; j < n; ++j) {
    const auto i = static_cast<std::size_t>(static_cast<double>(j) * step);
    points[i] = Vector3d(u(rng), u(rng), u(rng)).cast<float>();
  }
}

}  // namespace armap::registration::testing
