# armap_config: the rig file (firmware_config/rig.yaml) loader and emitter.
# yaml-cpp stays private: the public API is plain structs, so users need no YAML headers.
armap_library(armap_config
  SOURCES
    src/rig_config.cpp
    src/rig_config_loader.cpp
    src/rig_config_emitter.cpp
    src/scalar_text.cpp
    src/mounts_file.cpp
    src/shipped_files.cpp
    src/yaml_reader.cpp
    src/utf8_text.cpp
  DEPS armap_core
  PRIVATE_DEPS yaml-cpp)
# Where the rig file is when none is named (shipped_files.hpp): the installed copy beside the
# program, else the source tree's.
target_compile_definitions(armap_config PRIVATE
  ARMAP_SOURCE_RIG_PATH="${PROJECT_SOURCE_DIR}/firmware_config/rig.yaml"
  ARMAP_BIN_TO_DATA_DIR="${ARMAP_BIN_TO_DATA_DIR}")
