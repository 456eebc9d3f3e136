#include "armap/sim/camera/scene_shader.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "armap/sim/common/random.hpp"

namespace armap::sim {
namespace {

const std::array<Eigen::Vector3f, 8> kTops = {{{0.7f, 0.12f, 0.1f}, {0.1f, 0.3f, 0.65f}, {0.85f, 0.75f, 0.2f},
                                               {0.15f, 0.5f, 0.25f}, {0.85f, 0.85f, 0.82f}, {0.45f, 0.2f, 0.5f},
                                               {0.9f, 0.45f, 0.1f}, {0.2f, 0.6f, 0.65f}}};
const std::array<Eigen::Vector3f, 4> kTrousers = {
    {{0.12f, 0.14f, 0.22f}, {0.25f, 0.22f, 0.18f}, {0.08f, 0.08f, 0.08f}, {0.35f, 0.38f, 0.42f}}};
const std::array<Eigen::Vector3f, 4> kSkins = {
    {{0.8f, 0.6f, 0.48f}, {0.62f, 0.43f, 0.3f}, {0.42f, 0.28f, 0.2f}, {0.9f, 0.72f, 0.6f}}};

}  // namespace

SceneShader::SceneShader(const Scene& scene, const PeopleModel& people, std::uint64_t seed, const LightModel& light)
    : textures_(scene.materials, seed), light_(light) {
  Random rng(seed, "camera-people");
  for (std::size_t i = 0; i < people.size(); ++i) {
    PersonLook look;
    look.top = kTops[rng.below(kTops.size())];
    look.trousers = kTrousers[rng.below(kTrousers.size())];
    look.skin = kSkins[rng.below(kSkins.size())];
    people_.push_back(look);
    person_height_m_.push_back(people.spec(i).height_m);
  }
}

Eigen::Vector3f SceneShader::person_albedo(const RayHit& hit, const Eigen::Vector3d& point, double fp) const {
  const auto i = static_cast<std::size_t>(hit.person);
  const PersonLook& look = people_[i];
  const double h = person_height_m_[i];
  const double z = point.z();
  const Eigen::Vector3f& base = z > h - 0.25 ? look.skin : z > 0.45 * h ? look.top : look.trousers;
  // Folds and creases: noise round the body (the normal's azimuth, 0.25 m radius) and up it.
  const double around = std::atan2(hit.normal.y(), hit.normal.x()) * 0.25;
  const float m = 1.0f + 0.25f * textures_.noise().fbm(around + 3.0 * static_cast<double>(i), z, 0.15, 4, fp);
  return (base * m).cwiseMax(0.0f).cwiseMin(1.0f);
}

Eigen::Vector3f SceneShader::surface(const RayHit& hit, const Eigen::Vector3d& point, double footprint_m) const {
  const bool person = hit.dynamic && hit.person >= 0 && static_cast<std::size_t>(hit.person) < people_.size();
  const Eigen::Vector3f albedo =
      person ? person_albedo(hit, point, footprint_m) : textures_.albedo(hit.material, point, hit.normal, footprint_m);
  const auto cosine = static_cast<float>(std::max(0.0, hit.normal.dot(light_.to_light)));
  return albedo * (light_.ambient + (1.0f - light_.ambient) * cosine);
}

Eigen::Vector3f SceneShader::sky(const Eigen::Vector3d& d) const {
  const auto up = static_cast<float>(std::clamp(d.z(), -1.0, 1.0));
  if (up < 0.0f) return Eigen::Vector3f(0.22f, 0.2f, 0.18f);  // the ground beyond the scene
  const Eigen::Vector3f horizon(0.8f, 0.85f, 0.92f), zenith(0.35f, 0.5f, 0.85f);
  return horizon + std::sqrt(up) * (zenith - horizon);
}

}  // namespace armap::sim
