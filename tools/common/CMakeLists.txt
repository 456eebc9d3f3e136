# armap_tool_common: what every tool shares (tools/common/README.md): the command line policy
# (CLI11, exit codes, errors), numeric options with ranges, the progress reporter, --json output
# and the build's version. Every armap_tool() links it.
armap_library(armap_tool_common
  SOURCES
    src/build_version.cpp
    src/json_output.cpp
    src/number_options.cpp
    src/progress.cpp
    src/tool_cli.cpp
    ${ARMAP_BUILD_VERSION_CPP}
  DEPS CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(armap_tool_common armap_build_version)
