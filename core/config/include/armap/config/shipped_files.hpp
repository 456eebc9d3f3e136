// Where a program finds the files that ship with armap (the rig file, the simulator's scenes)
// when the user names none. One rule for every tool and the daemon, so a build tree and an
// installed copy (cmake --install) behave the same from any working directory:
//   1. the environment variable, if set and not empty (ARMAP_RIG, ARMAP_SCENE_DIR);
//   2. the installed copy, <prefix>/share/armap/..., when the running program is <prefix>/bin/NAME;
//   3. the source tree's copy (a program run from the build tree).
#pragma once

#include <string>

namespace armap::config {

// <prefix>/share/armap when the running program lives in <prefix>/bin and that folder exists;
// empty otherwise.
std::string installed_data_dir();

// The rule above for one shipped file or folder: `relative` is its path under share/armap,
// `source_tree_path` the absolute path of the source tree's copy.
std::string shipped_file_path(const char* env_var, const std::string& relative, const std::string& source_tree_path);

// The rig file used when none is named: $ARMAP_RIG, else share/armap/rig.yaml, else the source
// tree's firmware_config/rig.yaml.
std::string default_rig_path();

}  // namespace armap::config
