#include "mesh_builder.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "surface_visibility.hpp"

namespace armap::sim {
namespace {

Eigen::Vector3d at_z(const Eigen::Vector2d& xy, double z) { return {xy.x(), xy.y(), z}; }

}  // namespace

void MeshBuilder::add_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                               std::uint16_t material) {
  StaticMesh& mesh = scene_.mesh;
  const int base = static_cast<int>(mesh.vertices.size());
  mesh.vertices.push_back(a.cast<float>());
  mesh.vertices.push_back(b.cast<float>());
  mesh.vertices.push_back(c.cast<float>());
  mesh.triangles.emplace_back(base, base + 1, base + 2);
  mesh.triangle_material.push_back(material);
}

void MeshBuilder::add_quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                           const Eigen::Vector3d& d, std::uint16_t material) {
  // Shared corners are stored once so the surface sampler can recognise the quad (a, b, c, d)
  // as the two triangles (a, b, c), (a, c, d).
  StaticMesh& mesh = scene_.mesh;
  const int base = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3d* v : {&a, &b, &c, &d}) mesh.vertices.push_back(v->cast<float>());
  mesh.triangles.emplace_back(base, base + 1, base + 2);
  mesh.triangles.emplace_back(base, base + 2, base + 3);
  mesh.triangle_material.push_back(material);
  mesh.triangle_material.push_back(material);
}

void MeshBuilder::add_prism_occluder(const std::vector<Eigen::Vector2d>& ccw, double z_min, double z_max) {
  Occluder occ;
  occ.kind = Occluder::Kind::prism;
  occ.z_min = z_min;
  occ.z_max = z_max;
  occ.xy_min = ccw.front();
  occ.xy_max = ccw.front();
  for (std::size_t i = 0; i < ccw.size(); ++i) {
    const Eigen::Vector2d& p = ccw[i];
    const Eigen::Vector2d& q = ccw[(i + 1) % ccw.size()];
    const Eigen::Vector2d edge = q - p;
    if (edge.norm() < 1e-12) continue;
    const Eigen::Vector2d n = Eigen::Vector2d(edge.y(), -edge.x()).normalized();  // outward for ccw
    occ.half_planes.emplace_back(n.x(), n.y(), n.dot(p));
    occ.xy_min = occ.xy_min.cwiseMin(p);
    occ.xy_max = occ.xy_max.cwiseMax(p);
  }
  scene_.occluders.push_back(std::move(occ));
}

void MeshBuilder::add_box(const Eigen::Vector2d& centre_xy, double base_z_m, const Eigen::Vector3d& size_m,
                          double yaw_rad, std::uint16_t material) {
  const Eigen::Vector2d ux(std::cos(yaw_rad), std::sin(yaw_rad));
  const Eigen::Vector2d uy(-ux.y(), ux.x());
  const Eigen::Vector2d hx = 0.5 * size_m.x() * ux, hy = 0.5 * size_m.y() * uy;
  // Footprint counter-clockwise.
  const std::vector<Eigen::Vector2d> f = {centre_xy - hx - hy, centre_xy + hx - hy, centre_xy + hx + hy,
                                          centre_xy - hx + hy};
  const double z0 = base_z_m, z1 = base_z_m + size_m.z();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& p = f[static_cast<std::size_t>(i)];
    const Eigen::Vector2d& q = f[static_cast<std::size_t>((i + 1) % 4)];
    add_quad(at_z(p, z0), at_z(q, z0), at_z(q, z1), at_z(p, z1), material);
  }
  add_quad(at_z(f[0], z1), at_z(f[1], z1), at_z(f[2], z1), at_z(f[3], z1), material);
  add_quad(at_z(f[0], z0), at_z(f[3], z0), at_z(f[2], z0), at_z(f[1], z0), material);
  add_prism_occluder(f, z0, z1);
}

int MeshBuilder::cylinder_sides(double radius_m) {
  // With vertices at r_v = 2r / (1 + cos(pi/n)) the surface deviates from the circle by
  // r * tan^2(pi / 2n) both ways.
  int n = 8;
  while (radius_m * std::pow(std::tan(std::numbers::pi / (2.0 * n)), 2) > max_faceting_error_m && n < 512) ++n;
  return n;
}

void MeshBuilder::add_cylinder(const Eigen::Vector2d& centre_xy, double radius_m, double z_min_m, double z_max_m,
                               std::uint16_t material) {
  const int n = cylinder_sides(radius_m);
  const double r_vertex = 2.0 * radius_m / (1.0 + std::cos(std::numbers::pi / n));
  std::vector<Eigen::Vector2d> ring(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    ring[static_cast<std::size_t>(i)] = centre_xy + r_vertex * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  const Eigen::Vector3d top = at_z(centre_xy, z_max_m), bottom = at_z(centre_xy, z_min_m);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = ring[static_cast<std::size_t>(i)];
    const Eigen::Vector2d& q = ring[static_cast<std::size_t>((i + 1) % n)];
    add_quad(at_z(p, z_min_m), at_z(q, z_min_m), at_z(q, z_max_m), at_z(p, z_max_m), material);
    add_triangle(top, at_z(p, z_max_m), at_z(q, z_max_m), material);
    add_triangle(bottom, at_z(q, z_min_m), at_z(p, z_min_m), material);
  }
  Occluder occ;
  occ.kind = Occluder::Kind::cylinder;
  occ.centre = at_z(centre_xy, 0.0);
  // The polygon's inscribed circle, so the cylinder's own facets never fall inside it.
  occ.radii = Eigen::Vector3d::Constant(r_vertex * std::cos(std::numbers::pi / n) - 1e-4);
  occ.z_min = z_min_m;
  occ.z_max = z_max_m;
  occ.xy_min = centre_xy.array() - r_vertex;
  occ.xy_max = centre_xy.array() + r_vertex;
  scene_.occluders.push_back(std::move(occ));
}

void MeshBuilder::add_ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii_m, std::uint16_t material) {
  // Icosahedron, then each triangle split in four until the edges are <= 0.4 m on the ellipsoid (crowns are not smooth
  // anyway).
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  const double r_max = radii_m.maxCoeff();
  int levels = 0;
  double unit_edge = 1.05;  // icosahedron edge on the unit sphere
  while (unit_edge * r_max > 0.4 && levels < 5) {
    unit_edge /= 2.0;
    ++levels;
  }
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      const int id = static_cast<int>(v.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(f.size() * 4);
    for (const auto& tri : f) {
      const int ab = mid(tri[0], tri[1]), bc = mid(tri[1], tri[2]), ca = mid(tri[2], tri[0]);
      next.push_back({tri[0], ab, ca});
      next.push_back({tri[1], bc, ab});
      next.push_back({tri[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    f = std::move(next);
  }
  for (const auto& tri : f) {
    auto p = [&](int i) -> Eigen::Vector3d { return centre + v[static_cast<std::size_t>(i)].cwiseProduct(radii_m); };
    add_triangle(p(tri[0]), p(tri[1]), p(tri[2]), material);
  }
  Occluder occ;
  occ.kind = Occluder::Kind::ellipsoid;
  occ.centre = centre;
  // Flat facets sag inside the true ellipsoid by up to ~edge^2/6 (relative): shrink the
  // occluder below them so the crown's own surface is never culled.
  occ.radii = radii_m * (1.0 - unit_edge * unit_edge / 4.0 - 0.005);
  occ.z_min = centre.z() - radii_m.z();
  occ.z_max = centre.z() + radii_m.z();
  occ.xy_min = centre.head<2>() - radii_m.head<2>();
  occ.xy_max = centre.head<2>() + radii_m.head<2>();
  scene_.occluders.push_back(std::move(occ));
}

void MeshBuilder::finish() {
  StaticMesh& mesh = scene_.mesh;
  const SurfaceVisibility visibility(scene_);
  mesh.triangle_visible.assign(mesh.triangles.size(), 0);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& tri = mesh.triangles[i];
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(tri[0])].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(tri[1])].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(tri[2])].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    // A triangle is dropped only if no probe on it is visible; the sampler tests every sample
    // of the triangles kept, so partly hidden faces lose just their hidden part.
    bool any_visible = false;
    const std::array<Eigen::Vector3d, 7> probes = {centroid,
                                                   a + 0.01 * (centroid - a),
                                                   b + 0.01 * (centroid - b),
                                                   c + 0.01 * (centroid - c),
                                                   0.5 * (a + b) + 0.01 * (centroid - 0.5 * (a + b)),
                                                   0.5 * (b + c) + 0.01 * (centroid - 0.5 * (b + c)),
                                                   0.5 * (c + a) + 0.01 * (centroid - 0.5 * (c + a))};
    for (const auto& p : probes) any_visible = any_visible || visibility.visible(p, n);
    mesh.triangle_visible[i] = any_visible ? 1 : 0;
  }
  if (mesh.vertices.empty()) return;
  Eigen::Vector3f lo = mesh.vertices.front(), hi = mesh.vertices.front();
  for (const auto& p : mesh.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  scene_.bounds_min = lo.cast<double>();
  scene_.bounds_max = hi.cast<double>();
}

}  // namespace armap::sim
