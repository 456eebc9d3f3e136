#include "armap/sim/world/ray_caster.hpp"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "person_intersection.hpp"

namespace armap::sim {
namespace {

// Per triangle, the plane in double precision: Embree intersects in float (~1e-6 relative,
// 0.1 mm at 100 m); the hit distance is recomputed against this plane.
struct TrianglePlane {
  Eigen::Vector3d normal;  // unit, outward (counter-clockwise winding)
  double offset;           // normal . p for p on the plane
  double reflectivity;
  std::uint16_t material;  // index into Scene::materials
};

// The per-thread memory of the motion piece each person is on, so a ray usually needs two
// multiply-adds per person instead of a path search. Positions come from the piece formula
// either way, so results do not depend on what was cached.
struct PieceCache {
  const void* owner = nullptr;
  std::uint64_t generation = 0;
  std::vector<PersonMotionPiece> pieces;
};

std::uint64_t next_generation() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<TrianglePlane> planes;  // per mesh triangle
  const PeopleModel* people = nullptr;
  std::vector<PersonCylinder> cylinders;  // static part: radius, height, bounding box of the path
  std::uint64_t generation = 0;

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }

  // Up to 16 rays from one origin with one Embree packet (lidar firings are that coherent).
  void intersect_static16(const Eigen::Vector3d& o, const Eigen::Vector3d* d, std::size_t n, double max_range_m,
                          RayHit* hits, std::uint8_t* got) const {
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const float tfar = static_cast<float>(max_range_m * (1.0 + 1e-5) + 1e-4);
    for (std::size_t i = 0; i < 16; ++i) {
      const bool on = i < n;
      valid[i] = on ? -1 : 0;
      const Eigen::Vector3d& di = d[on ? i : 0];
      rh.ray.org_x[i] = static_cast<float>(o.x());
      rh.ray.org_y[i] = static_cast<float>(o.y());
      rh.ray.org_z[i] = static_cast<float>(o.z());
      rh.ray.dir_x[i] = static_cast<float>(di.x());
      rh.ray.dir_y[i] = static_cast<float>(di.y());
      rh.ray.dir_z[i] = static_cast<float>(di.z());
      rh.ray.tnear[i] = 0.0f;
      rh.ray.tfar[i] = tfar;
      rh.ray.time[i] = 0.0f;
      rh.ray.mask[i] = 0xFFFFFFFFu;
      rh.ray.id[i] = static_cast<unsigned>(i);
      rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene, &context, &rh);
    for (std::size_t i = 0; i < n; ++i) {
      got[i] = 0;
      if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
      got[i] = finish_hit(o, d[i], max_range_m, rh.hit.primID[i], rh.ray.tfar[i], hits[i]) ? 1 : 0;
    }
  }

  bool finish_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range_m, unsigned prim, float t_embree,
                  RayHit& hit) const {
    const TrianglePlane& pl = planes[prim];
    const double denom = pl.normal.dot(d);
    double range = static_cast<double>(t_embree);
    if (std::abs(denom) > 1e-9) range = (pl.offset - pl.normal.dot(o)) / denom;
    if (!(range > 0.0) || range > max_range_m) return false;
    hit.range_m = range;
    hit.normal = denom > 0.0 ? Eigen::Vector3d(-pl.normal) : pl.normal;
    hit.reflectivity = pl.reflectivity;
    hit.dynamic = false;
    hit.material = pl.material;
    hit.person = -1;
    return true;
  }

  // People in front of the static hit (if found) or within max_range_m; updates hit.
  bool intersect_people(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir, double max_range_m, double t_s,
                        bool found, RayHit& hit) const {
    if (cylinders.empty()) return found;
    const double limit_m = found ? hit.range_m : max_range_m;
    const RaySegment2d seg = RaySegment2d::make(origin, unit_dir, limit_m);
    thread_local PieceCache cache;
    double best_m = limit_m;
    int best_person = -1;
    Eigen::Vector3d best_normal = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < cylinders.size(); ++i) {
      const PersonCylinder& cyl = cylinders[i];
      if (!seg.may_reach(cyl)) continue;
      if (cache.owner != this || cache.generation != generation) {
        cache.owner = this;
        cache.generation = generation;
        cache.pieces.assign(cylinders.size(), PersonMotionPiece{0.0, -1.0, {}, {}, 0.0});
      }
      PersonMotionPiece& pc = cache.pieces[i];
      if (!(t_s >= pc.t_begin_s && t_s < pc.t_end_s)) pc = people->piece(i, t_s);
      double range_m = 0.0;
      Eigen::Vector3d normal;
      const Eigen::Vector2d centre = pc.at(t_s);
      if (!seg.may_reach_at(centre, cyl.radius_m)) continue;  // not where the person is now
      if (cyl.intersect(centre, origin, unit_dir, best_m, range_m, normal)) {
        best_m = range_m;
        best_person = static_cast<int>(i);
        best_normal = normal;
      }
    }
    if (best_person < 0) return found;
    hit.range_m = best_m;
    hit.normal = best_normal;
    hit.reflectivity = people->spec(static_cast<std::size_t>(best_person)).reflectivity;
    hit.dynamic = true;
    hit.material = 0;
    hit.person = best_person;
    return true;
  }

  bool intersect_static(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range_m, RayHit& hit) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(o.x());
    rh.ray.org_y = static_cast<float>(o.y());
    rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(d.x());
    rh.ray.dir_y = static_cast<float>(d.y());
    rh.ray.dir_z = static_cast<float>(d.z());
    rh.ray.tnear = 0.0f;
    // A little beyond the limit: the exact range is decided in double below.
    rh.ray.tfar = static_cast<float>(max_range_m * (1.0 + 1e-5) + 1e-4);
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    return finish_hit(o, d, max_range_m, rh.hit.primID, rh.ray.tfar, hit);
  }
};

// One triangle geometry (Embree's quad primitive measured 20 % slower here).
void RayCaster::build_geometry(Impl& m, const Scene& scene) {
  const StaticMesh& mesh = scene.mesh;
  m.planes.reserve(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(t[0])].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(t[1])].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(t[2])].cast<double>();
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    n = len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::UnitZ();
    const std::uint16_t mat = i < mesh.triangle_material.size() ? mesh.triangle_material[i] : std::uint16_t{0};
    const double refl = mat < scene.materials.size() ? scene.materials[mat].reflectivity : 50.0;
    m.planes.push_back({n, n.dot((a + b + c) / 3.0), refl, mat});
  }
  std::vector<unsigned> triangles;
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) triangles.push_back(static_cast<unsigned>(t[k]));
  if (triangles.empty()) return;
  {
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + static_cast<std::size_t>(k)] = mesh.vertices[i][k];
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
    std::copy(triangles.begin(), triangles.end(), idx);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(m.scene, geom);
    rtcReleaseGeometry(geom);
  }
}

RayCaster::RayCaster(const Scene& scene, const PeopleModel& people) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  // One worker thread: the BVH (and so every hit) is the same run to run.
  m.device = rtcNewDevice("threads=1");
  if (m.device == nullptr) throw std::runtime_error("Embree: rtcNewDevice failed");
  m.scene = rtcNewScene(m.device);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  // Watertight: a lidar ray through the shared edge of two triangles must not slip through.
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  build_geometry(m, scene);
  rtcCommitScene(m.scene);
  if (rtcGetDeviceError(m.device) != RTC_ERROR_NONE) throw std::runtime_error("Embree: building the scene failed");

  m.people = &people;
  for (std::size_t i = 0; i < people.size(); ++i) m.cylinders.push_back(PersonCylinder::from_spec(people.spec(i)));
  m.generation = next_generation();
}

RayCaster::~RayCaster() = default;

bool RayCaster::cast_static(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir, double max_range_m,
                            RayHit& hit) const {
  return impl_->intersect_static(origin, unit_dir, max_range_m, hit);
}

bool RayCaster::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir, double max_range_m, double t_s,
                     RayHit& hit) const {
  const bool found = impl_->intersect_static(origin, unit_dir, max_range_m, hit);
  return impl_->intersect_people(origin, unit_dir, max_range_m, t_s, found, hit);
}

void RayCaster::cast_fan(const Eigen::Vector3d& origin, const Eigen::Vector3d* unit_dirs, const double* t_s,
                         std::size_t n, double max_range_m, RayHit* hits, std::uint8_t* got) const {
  cast_static_fan(origin, unit_dirs, n, max_range_m, hits, got);
  for (std::size_t i = 0; i < n; ++i)
    got[i] = impl_->intersect_people(origin, unit_dirs[i], max_range_m, t_s[i], got[i] != 0, hits[i]) ? 1 : 0;
}

}  // namespace armap::sim

namespace armap::sim {

void RayCaster::cast_static_fan(const Eigen::Vector3d& origin, const Eigen::Vector3d* unit_dirs, std::size_t n,
                                double max_range_m, RayHit* hits, std::uint8_t* got) const {
  for (std::size_t k = 0; k < n; k += 16)
    impl_->intersect_static16(origin, unit_dirs + k, std::min<std::size_t>(16, n - k), max_range_m, hits + k, got + k);
}

}  // namespace armap::sim
