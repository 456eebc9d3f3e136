#include "armap/config/rig_config.hpp"

namespace armap::config {

int RigConfig::lidar_index(const std::string& id) const {
  for (std::size_t i = 0; i < lidars.size(); ++i) {
    if (lidars[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

const char* to_string(ReturnMode mode) {
  switch (mode) {
    case ReturnMode::kStrongest:
      return "strongest";
    case ReturnMode::kLast:
      return "last";
    case ReturnMode::kDual:
      return "dual";
  }
  return "strongest";  // unreachable for valid enum values; keeps -Wreturn-type quiet
}

const char* to_string(CanTransportKind kind) { return kind == CanTransportKind::kUnix ? "unix" : "socketcan"; }

const char* to_string(CameraBackendKind kind) { return kind == CameraBackendKind::kDirectory ? "directory" : "v4l2"; }

std::optional<ReturnMode> return_mode_from_string(std::string_view text) {
  for (ReturnMode mode : {ReturnMode::kStrongest, ReturnMode::kLast, ReturnMode::kDual}) {
    if (text == to_string(mode)) return mode;
  }
  return std::nullopt;
}

}  // namespace armap::config
