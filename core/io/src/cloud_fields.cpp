#include "cloud_fields.hpp"

#include <cmath>

namespace armap::io::detail {

namespace {
std::size_t idx(CloudField f) { return static_cast<std::size_t>(f); }
}  // namespace

CloudField cloud_field_for(std::string_view name, bool is_float) {
  if (name == "x") return CloudField::kX;
  if (name == "y") return CloudField::kY;
  if (name == "z") return CloudField::kZ;
  if (name == "nx" || name == "normal_x") return CloudField::kNx;
  if (name == "ny" || name == "normal_y") return CloudField::kNy;
  if (name == "nz" || name == "normal_z") return CloudField::kNz;
  if (name == "intensity") return CloudField::kIntensity;
  if (name == "ring" || name == "channel") return CloudField::kRing;
  if (name == "observations") return CloudField::kObservations;
  if (is_float && (name == "t" || name == "time" || name == "timestamp")) return CloudField::kTime;
  return CloudField::kIgnore;
}

std::string CloudBuilder::declare(CloudField field, std::string_view name, bool float32) {
  if (field == CloudField::kIgnore) return {};
  if (present_[idx(field)]) return "field '" + std::string(name) + "' given twice (or under two names)";
  present_[idx(field)] = true;
  if (field == CloudField::kTime) time_float32_ = float32;
  return {};
}

std::string CloudBuilder::finish_declaration() {
  if (!present_[idx(CloudField::kX)] || !present_[idx(CloudField::kY)] || !present_[idx(CloudField::kZ)]) {
    return "no x, y and z fields";
  }
  const int normals =
      int{present_[idx(CloudField::kNx)]} + int{present_[idx(CloudField::kNy)]} + int{present_[idx(CloudField::kNz)]};
  if (normals != 0 && normals != 3) return "normal given only partly (need all of nx ny nz)";
  normals_ = normals == 3;
  return {};
}

std::string CloudBuilder::set_stamp(std::int64_t stamp_tst_us) {
  if (cloud_.stamp_tst_us) return "a second stamp_tst_us comment";
  cloud_.stamp_tst_us = stamp_tst_us;
  return {};
}

void CloudBuilder::reserve(std::size_t n) {
  cloud_.points.reserve(n);
  if (normals_) cloud_.normals.reserve(n);
  if (present_[idx(CloudField::kIntensity)]) cloud_.intensity.reserve(n);
  if (present_[idx(CloudField::kRing)]) cloud_.ring.reserve(n);
  if (present_[idx(CloudField::kObservations)]) cloud_.observations.reserve(n);
  if (present_[idx(CloudField::kTime)]) cloud_.time_s.reserve(n);
}

std::string CloudBuilder::commit() {
  const auto& v = values_;
  if (present_[idx(CloudField::kRing)]) {
    const double r = v[idx(CloudField::kRing)];
    if (!(r >= 0.0 && r <= 65535.0) || r != std::floor(r)) return "ring value not an integer in 0..65535";
    cloud_.ring.push_back(static_cast<std::uint16_t>(r));
  }
  if (present_[idx(CloudField::kObservations)]) {
    const double n = v[idx(CloudField::kObservations)];
    if (!(n >= 0.0 && n <= 4294967295.0) || n != std::floor(n)) return "observations value not an integer in 0..2^32-1";
    cloud_.observations.push_back(static_cast<std::uint32_t>(n));
  }
  cloud_.points.emplace_back(static_cast<float>(v[idx(CloudField::kX)]), static_cast<float>(v[idx(CloudField::kY)]),
                             static_cast<float>(v[idx(CloudField::kZ)]));
  if (normals_) {
    cloud_.normals.emplace_back(static_cast<float>(v[idx(CloudField::kNx)]),
                                static_cast<float>(v[idx(CloudField::kNy)]),
                                static_cast<float>(v[idx(CloudField::kNz)]));
  }
  if (present_[idx(CloudField::kIntensity)])
    cloud_.intensity.push_back(static_cast<float>(v[idx(CloudField::kIntensity)]));
  if (present_[idx(CloudField::kTime)]) {
    const double t = v[idx(CloudField::kTime)];
    cloud_.time_s.push_back(time_float32_ ? static_cast<double>(static_cast<float>(t)) : t);
  }
  return {};
}

}  // namespace armap::io::detail
