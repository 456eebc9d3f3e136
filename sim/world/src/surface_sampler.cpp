#include "armap/sim/world/surface_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "surface_visibility.hpp"

namespace armap::sim {
namespace {

Eigen::Vector3d vertex(const StaticMesh& mesh, int i) {
  return mesh.vertices[static_cast<std::size_t>(i)].cast<double>();
}

// Triangles i, i+1 as MeshBuilder writes a planar parallelogram (a, b, c, d): (a, b, c), (a, c, d).
bool parallelogram_at(const StaticMesh& mesh, std::size_t i) {
  if (i + 1 >= mesh.triangles.size()) return false;
  const Eigen::Vector3i& t0 = mesh.triangles[i];
  const Eigen::Vector3i& t1 = mesh.triangles[i + 1];
  if (t0[0] != t1[0] || t0[2] != t1[1]) return false;
  const Eigen::Vector3d a = vertex(mesh, t0[0]), b = vertex(mesh, t0[1]), c = vertex(mesh, t0[2]),
                        d = vertex(mesh, t1[2]);
  return (a + c - b - d).norm() < 1e-4 * std::max(1.0, (c - a).norm());
}

class Sampler {
 public:
  // Counting only when out is null.
  Sampler(const Scene& scene, double spacing_m, SurfaceSamples* out)
      : visibility_(scene), spacing_(spacing_m), out_(out) {}
  std::size_t count() const { return count_; }

  // A cell-centred grid: every point of the parallelogram is within half a cell diagonal
  // (< spacing) of a sample, and neighbouring faces' samples never coincide.
  void parallelogram(const Eigen::Vector3d& a, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                     const Eigen::Vector3d& n) {
    const long n1 = cells(e1.norm()), n2 = cells(e2.norm());
    for (long j = 0; j < n2; ++j)
      for (long i = 0; i < n1; ++i)
        emit(a + (static_cast<double>(i) + 0.5) / static_cast<double>(n1) * e1 +
                 (static_cast<double>(j) + 0.5) / static_cast<double>(n2) * e2,
             n);
  }

  // Split into k^2 similar sub-triangles with edges <= spacing, one sample at each centroid
  // (within 0.58 spacing of every point of its sub-triangle).
  void triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                const Eigen::Vector3d& n) {
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const long k = cells(longest);
    const Eigen::Vector3d u = (b - a) / static_cast<double>(k), v = (c - a) / static_cast<double>(k);
    for (long i = 0; i < k; ++i)
      for (long j = 0; i + j < k; ++j) {
        const Eigen::Vector3d p = a + static_cast<double>(i) * u + static_cast<double>(j) * v;
        emit(p + (u + v) / 3.0, n);                           // upright sub-triangle
        if (i + j + 1 < k) emit(p + 2.0 * (u + v) / 3.0, n);  // inverted one beside it
      }
  }

 private:
  // Float vertices make a 0.8 m edge 0.80000001 m: without the slack it would get an extra row.
  long cells(double length_m) const { return std::max(1L, static_cast<long>(std::ceil(length_m / spacing_ - 1e-4))); }
  void emit(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    if (!visibility_.visible(p, n)) return;
    ++count_;
    if (out_ == nullptr) return;
    out_->points.push_back(p.cast<float>());
    out_->normals.push_back(n.cast<float>());
  }

  SurfaceVisibility visibility_;
  double spacing_;
  SurfaceSamples* out_;
  std::size_t count_ = 0;
};

// Walks the visible faces; after each face, hands the buffer to `flush` (which may empty it).
template <typename Flush>
std::size_t walk_faces(const Scene& scene, double spacing_m, SurfaceSamples* buffer, Flush&& flush) {
  if (!(spacing_m > 0.0)) throw std::invalid_argument("sample_surfaces: spacing must be positive");
  Sampler sampler(scene, spacing_m, buffer);
  const StaticMesh& mesh = scene.mesh;
  auto visible = [&](std::size_t i) { return i >= mesh.triangle_visible.size() || mesh.triangle_visible[i] != 0; };
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    const Eigen::Vector3d a = vertex(mesh, t[0]), b = vertex(mesh, t[1]), c = vertex(mesh, t[2]);
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (cross.norm() <= 0.0) continue;
    const Eigen::Vector3d n = cross.normalized();
    if (parallelogram_at(mesh, i)) {
      if (visible(i) || visible(i + 1)) sampler.parallelogram(a, b - a, vertex(mesh, mesh.triangles[i + 1][2]) - a, n);
      ++i;
    } else if (visible(i)) {
      sampler.triangle(a, b, c, n);
    }
    flush(false);
  }
  flush(true);
  return sampler.count();
}

}  // namespace

SurfaceSamples sample_surfaces(const Scene& scene, double spacing_m) {
  SurfaceSamples out;
  walk_faces(scene, spacing_m, &out, [](bool) {});
  return out;
}

void sample_surfaces_chunked(const Scene& scene, double spacing_m, std::size_t chunk_points,
                             const std::function<void(const SurfaceSamples& chunk)>& sink) {
  SurfaceSamples buffer;
  walk_faces(scene, spacing_m, &buffer, [&](bool last) {
    if (buffer.points.empty() || (!last && buffer.points.size() < chunk_points)) return;
    sink(buffer);
    buffer.points.clear();
    buffer.normals.clear();
  });
}

std::size_t count_surface_samples(const Scene& scene, double spacing_m) {
  return walk_faces(scene, spacing_m, nullptr, [](bool) {});
}

double sampled_surface_area_m2(const Scene& scene) {
  const StaticMesh& mesh = scene.mesh;
  auto visible = [&](std::size_t i) { return i >= mesh.triangle_visible.size() || mesh.triangle_visible[i] != 0; };
  double area = 0.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    const double cross = (vertex(mesh, t[1]) - vertex(mesh, t[0])).cross(vertex(mesh, t[2]) - vertex(mesh, t[0])).norm();
    if (parallelogram_at(mesh, i)) {
      if (visible(i) || visible(i + 1)) area += cross;  // walk_faces samples the whole parallelogram
      ++i;
    } else if (visible(i)) {
      area += 0.5 * cross;
    }
  }
  return area;
}

}  // namespace armap::sim
