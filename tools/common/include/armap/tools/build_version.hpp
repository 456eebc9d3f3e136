// The version of this build, for --version and for what the tools write into their outputs.
// Defined in a source generated at build time (cmake/write_build_version.cmake).
#pragma once

#include <string>
#include <string_view>

namespace armap::tools {

const char* project_version();  // project(VERSION) of the top CMakeLists.txt, e.g. "0.1.0"
const char* git_describe();     // `git describe --always` of the checkout, "" when built without git
bool git_dirty();               // the checkout had uncommitted changes to tracked files

// "armap-odom 0.1.0 (git 5e7c375, dirty)", or "... (no git information)" for a build outside git.
std::string version_line(std::string_view tool);

}  // namespace armap::tools
