# Install layout (cmake --install build --prefix P): the tools in P/bin, the files they read when
# none is named in P/share/armap (rig.yaml, scenes/). The tools find that folder from their own
# location (core/config shipped_files.hpp), so a prefix can be chosen at install time and moved.
include(GNUInstallDirs)
set(ARMAP_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/armap")
# The path from bin/ to share/armap, compiled into the locator ("../share/armap" by default).
file(RELATIVE_PATH ARMAP_BIN_TO_DATA_DIR "/${CMAKE_INSTALL_BINDIR}" "/${ARMAP_INSTALL_DATADIR}")

install(FILES "${PROJECT_SOURCE_DIR}/firmware_config/rig.yaml" DESTINATION "${ARMAP_INSTALL_DATADIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/sim/scenes/" DESTINATION "${ARMAP_INSTALL_DATADIR}/scenes"
        FILES_MATCHING PATTERN "*.yaml")
