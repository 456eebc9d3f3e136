// Internal: which PLY property / PCD field fills which PointCloud member, and the per-point
// accumulation shared by both readers.
//
// Names: x y z; nx ny nz or normal_x normal_y normal_z; intensity; ring or channel (nebula's name
// for the laser index); observations (a fused map's scan count); t, time or timestamp as seconds, but only when stored as float/double:
// integer time fields have no agreed unit (Ouster's uint32 "t" is ns, nebula's uint32
// "time_stamp" is ns in one version and epoch seconds in another), so they are ignored like any
// unknown field rather than guessed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "armap/io/point_cloud.hpp"

namespace armap::io::detail {

enum class CloudField : std::uint8_t { kIgnore, kX, kY, kZ, kNx, kNy, kNz, kIntensity, kRing, kTime, kObservations, kCount };

CloudField cloud_field_for(std::string_view name, bool is_float);

// Collects values field by field, point by point, into a PointCloud.
class CloudBuilder {
 public:
  // Marks the fields present. Returns a reason if the set is unusable (no x/y/z, a partial normal,
  // a field given twice); `name` is the field's name in the file. A time stored as float32 keeps
  // float32 values when read from text too (its shortest text is not the float's exact decimal).
  std::string declare(CloudField field, std::string_view name, bool float32 = false);
  std::string finish_declaration();
  void reserve(std::size_t n);

  void set(CloudField field, double v) { values_[static_cast<std::size_t>(field)] = v; }
  // Appends the point whose values were set; a reason if a value cannot be stored.
  std::string commit();

  // The header's stamp comment; a reason if the cloud has one already.
  std::string set_stamp(std::int64_t stamp_tst_us);

  PointCloud take() { return std::move(cloud_); }
  std::size_t size() const { return cloud_.points.size(); }

 private:
  std::array<bool, static_cast<std::size_t>(CloudField::kCount)> present_{};
  std::array<double, static_cast<std::size_t>(CloudField::kCount)> values_{};
  PointCloud cloud_;
  bool normals_ = false;
  bool time_float32_ = false;
};

}  // namespace armap::io::detail
