// Ray casting against a scene: Embree for the static mesh, analytic cylinders for the people.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "armap/sim/world/people.hpp"
#include "armap/sim/world/scene.hpp"

namespace armap::sim {

struct RayHit {
  double range_m = 0.0;                              // distance from the ray origin to the hit
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, facing the ray
  double reflectivity = 0.0;                         // of the material hit
  bool dynamic = false;                              // hit a person
  std::uint16_t material = 0;                        // static hit: index into Scene::materials
  std::int32_t person = -1;                          // dynamic hit: index into the PeopleModel, else -1
};

class RayCaster {
 public:
  // Builds the acceleration structure once (single-threaded Embree device, so results are
  // identical run to run). The scene is copied in; `people` must outlive the caster.
  // cast() and cast_fan() are const and safe to call from several threads at once.
  RayCaster(const Scene& scene, const PeopleModel& people);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // First hit along origin + s * unit_dir for s in (0, max_range_m], with people at time t_s.
  bool cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir, double max_range_m, double t_s,
            RayHit& hit) const;
  // Static geometry only.
  bool cast_static(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir, double max_range_m,
                   RayHit& hit) const;
  // n rays from one origin (a lidar firing), ray i at time t_s[i]: the same hits as cast() for
  // each (to float rounding of Embree's own test), ~2.5x faster (Embree 16-ray packets).
  // got[i] = 1 where hits[i] is set.
  void cast_fan(const Eigen::Vector3d& origin, const Eigen::Vector3d* unit_dirs, const double* t_s, std::size_t n,
                double max_range_m, RayHit* hits, std::uint8_t* got) const;
  // The same, static geometry only.
  void cast_static_fan(const Eigen::Vector3d& origin, const Eigen::Vector3d* unit_dirs, std::size_t n,
                       double max_range_m, RayHit* hits, std::uint8_t* got) const;

 private:
  struct Impl;
  static void build_geometry(Impl& impl, const Scene& scene);
  std::unique_ptr<Impl> impl_;
};

}  // namespace armap::sim
