// Where the built-in scenes live: the shipped-file rule of armap/config/shipped_files.hpp
// (ARMAP_SCENE_DIR, else the installed share/armap/scenes, else the source tree's sim/scenes).
#include <string>

#include "armap/config/shipped_files.hpp"
#include "armap/sim/world/scene.hpp"

#ifndef ARMAP_DEFAULT_SCENE_DIR
#error "ARMAP_DEFAULT_SCENE_DIR must be defined by the build"
#endif

namespace armap::sim {

std::string default_scene_dir() {
  return config::shipped_file_path("ARMAP_SCENE_DIR", "scenes", ARMAP_DEFAULT_SCENE_DIR);
}

std::string scene_path(const std::string& name) { return default_scene_dir() + "/" + name + ".yaml"; }

}  // namespace armap::sim
