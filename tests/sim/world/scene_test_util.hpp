// Helpers for the sim/world tests: scenes written to a temporary file from inline YAML.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "armap/sim/world/scene.hpp"

namespace armap::sim::test {

inline std::string write_temp_scene(const std::string& name, const std::string& yaml) {
  const auto dir = std::filesystem::temp_directory_path() / "armap_sim_world_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / (name + ".yaml");
  std::ofstream(path) << yaml;
  return path.string();
}

// A scene header with one material and a route, to which tests append geometry.
inline std::string minimal_scene(const std::string& geometry, const std::string& extra = "") {
  // An open two-point route: a closed one would double back on itself.
  return "name: t\n"
         "materials:\n"
         "  - {name: m, reflectivity: 42}\n"
         "geometry:\n" +
         geometry +
         "route:\n"
         "  loop_back_to_start: false\n"
         "  waypoints: [[0, 0], [1, 0]]\n" +
         extra;
}

}  // namespace armap::sim::test
