#include "armap/mesh/mesh_raycaster.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include <embree3/rtcore.h>

namespace armap::mesh {

struct MeshRayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::size_t triangles = 0;
  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
};

MeshRayCaster::MeshRayCaster(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (const std::string problem = mesh_problem(mesh); !problem.empty()) throw MeshError("ray caster: " + problem);
  impl_->device = rtcNewDevice("threads=1");
  if (impl_->device == nullptr) throw MeshError("Embree: rtcNewDevice failed");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  if (!mesh.triangles.empty()) {
    RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree reads 16 bytes at the last vertex: one float of padding.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) std::memcpy(v + 3 * i, mesh.vertices[i].data(), 3 * sizeof(float));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) idx[3 * t + static_cast<std::size_t>(k)] = mesh.triangles[t][static_cast<std::size_t>(k)];
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(impl_->scene, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) throw MeshError("Embree: building the mesh's scene failed");
  impl_->triangles = mesh.triangles.size();
}

MeshRayCaster::~MeshRayCaster() = default;

std::size_t MeshRayCaster::triangles() const { return impl_->triangles; }

void MeshRayCaster::ranges(const Eigen::Vector3f& o, std::span<const Eigen::Vector3f> dirs, float max_range_m,
                           std::span<float> range) const {
  if (range.size() != dirs.size()) throw MeshError("MeshRayCaster::ranges: one range per direction expected");
  std::fill(range.begin(), range.end(), 0.0f);
  if (impl_->triangles == 0 || !o.allFinite()) return;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // a lens's neighbouring pixels: one origin, near directions
  for (std::size_t begin = 0; begin < dirs.size(); begin += 16) {
    const std::size_t n = std::min<std::size_t>(16, dirs.size() - begin);
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (std::size_t i = 0; i < 16; ++i) {
      const bool on = i < n && dirs[begin + i].allFinite();
      valid[i] = on ? -1 : 0;
      const Eigen::Vector3f d = on ? dirs[begin + i] : Eigen::Vector3f::UnitZ();
      rh.ray.org_x[i] = o.x();
      rh.ray.org_y[i] = o.y();
      rh.ray.org_z[i] = o.z();
      rh.ray.dir_x[i] = d.x();
      rh.ray.dir_y[i] = d.y();
      rh.ray.dir_z[i] = d.z();
      rh.ray.tnear[i] = 0.0f;
      rh.ray.tfar[i] = max_range_m;
      rh.ray.time[i] = 0.0f;
      rh.ray.mask[i] = 0xFFFFFFFFu;
      rh.ray.id[i] = static_cast<unsigned>(i);
      rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &context, &rh);
    for (std::size_t i = 0; i < n; ++i) {
      if (valid[i] == 0 || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
      range[begin + i] = rh.ray.tfar[i];  // unit directions: t is the range
    }
  }
}

}  // namespace armap::mesh
