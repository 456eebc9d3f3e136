// The colour a lens sees along a ray: the surface's albedo (surface_texture.hpp) or a person's
// clothes, lit by one fixed light from above (a cosine term over an ambient floor), or the sky
// where the ray leaves the scene. Linear RGB before the capture's exposure.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "armap/sim/camera/surface_texture.hpp"
#include "armap/sim/world/people.hpp"
#include "armap/sim/world/ray_caster.hpp"
#include "armap/sim/world/scene.hpp"

namespace armap::sim {

// A person's colours, by height on the body: trousers below the hip, a top above, skin and hair
// at the head.
struct PersonLook {
  Eigen::Vector3f trousers, top, skin;
};

struct LightModel {
  Eigen::Vector3d to_light = Eigen::Vector3d(0.3, 0.2, 0.93).normalized();  // world frame, unit
  float ambient = 0.5f;  // share of the light every surface gets whatever its orientation
};

class SceneShader {
 public:
  // Materials from the scene, one look per person of `people` (seeded), the default light.
  SceneShader(const Scene& scene, const PeopleModel& people, std::uint64_t seed, const LightModel& light = {});

  // Linear RGB of a hit at `point` (world), seen by a pixel with footprint_m there.
  Eigen::Vector3f surface(const RayHit& hit, const Eigen::Vector3d& point, double footprint_m) const;
  // Linear RGB of a ray that hits nothing (world direction, unit).
  Eigen::Vector3f sky(const Eigen::Vector3d& direction) const;

  const SurfaceTextures& textures() const { return textures_; }
  const PersonLook& person(std::size_t i) const { return people_[i]; }

 private:
  Eigen::Vector3f person_albedo(const RayHit& hit, const Eigen::Vector3d& point, double footprint_m) const;

  SurfaceTextures textures_;
  std::vector<PersonLook> people_;
  std::vector<double> person_height_m_;
  LightModel light_;
};

}  // namespace armap::sim
