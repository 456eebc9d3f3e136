// Where the built-in scenes live: ARMAP_SCENE_DIR overrides the source tree's sim/scenes (so an
// installed or relocated build still finds them).
#include <cstdlib>
#include <string>

#include "armap/sim/scene.hpp"

#ifndef ARMAP_DEFAULT_SCENE_DIR
#error "ARMAP_DEFAULT_SCENE_DIR must be defined by the build"
#endif

namespace armap::sim {

std::string default_scene_dir() {
  if (const char* dir = std::getenv("ARMAP_SCENE_DIR"); dir != nullptr && *dir != '\0') return dir;
  return ARMAP_DEFAULT_SCENE_DIR;
}

std::string scene_path(const std::string& name) { return default_scene_dir() + "/" + name + ".yaml"; }

}  // namespace armap::sim
