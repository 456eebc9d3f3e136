add_subdirectory(support)
# tests/ mirrors the source tree (tests/core/<lib>, tests/drivers/<lib>, tests/sim/<lib>, tests/tools);
# tests/fuzz holds the libFuzzer targets, tests/real the checks on third-party recordings.
add_subdirectory(core)
add_subdirectory(core/io)
add_subdirectory(core/config)
add_subdirectory(core/bundle)
add_subdirectory(drivers)
add_subdirectory(fuzz)
add_subdirectory(sim/world)
add_subdirectory(sim/sensors)
add_subdirectory(daemon)  # before tools/: defines armap_dds_test, which tools/armap-pad uses
add_subdirectory(tools)
add_subdirectory(interop)
add_subdirectory(docs)
foreach(_armap_dir core/clock core/features core/registration core/odometry core/eval drivers/bundle_input tools/armap-odom real)
  add_subdirectory(${_armap_dir})
endforeach()
