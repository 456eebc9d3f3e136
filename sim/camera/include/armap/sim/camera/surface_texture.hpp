// What each material of a scene looks like to the camera: a procedural texture chosen by the
// material's name (tiles, carpet, wood grain, paint, concrete, brick, brushed metal, foliage,
// glass), coloured by its palette and brightened by its reflectivity, with seeded variation. Built
// for feature detectors: every surface has structure from a metre down to millimetres (value
// noise octaves and the pattern's edges), filtered to the pixel's footprint so that what a pixel
// shows does not sparkle with the viewpoint (docs/simulator.md "Lens images").
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "armap/sim/camera/value_noise.hpp"
#include "armap/sim/world/scene.hpp"

namespace armap::sim {

enum class SurfacePattern : std::uint8_t { kPaint, kTiles, kCarpet, kWood, kConcrete, kBrick, kMetal, kFoliage, kGlass, kPlain };

const char* to_string(SurfacePattern pattern);

struct SurfaceStyle {
  SurfacePattern pattern = SurfacePattern::kPlain;
  Eigen::Vector3f colour = Eigen::Vector3f::Constant(0.5f);  // mean linear RGB albedo
  double cell_m = 0.3;                                        // tile side, plank width, brick length
  std::uint32_t salt = 0;                                     // the material's own random cells
};

// The look of a material by its name (case as in the scene files: "ceiling_tile", "carpet", ...;
// an unknown name gets plain noise) and its RS-16 reflectivity (0..100 diffuse: the albedo's
// brightness), varied by the seed.
SurfaceStyle style_for_material(const Material& material, std::uint64_t seed);

// The planar texture coordinates of a point on a face: the two world axes across the normal's
// dominant axis (floors and ceilings: x, y; walls: the horizontal axis along them, z).
Eigen::Vector2d face_coordinates(const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

class SurfaceTextures {
 public:
  SurfaceTextures(const std::vector<Material>& materials, std::uint64_t seed);

  // Linear RGB albedo of `material` at a world point on a face with this unit normal, for a pixel
  // whose footprint there is footprint_m. An index past the scene's materials reads as the first.
  Eigen::Vector3f albedo(std::uint16_t material, const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                         double footprint_m) const;

  const SurfaceStyle& style(std::uint16_t material) const;
  const ValueNoise& noise() const { return noise_; }

 private:
  std::vector<SurfaceStyle> styles_;
  ValueNoise noise_;
};

}  // namespace armap::sim
