# sim/: the synthetic-scan simulator behind armap-sim (the project's built-in default data).
# world/ knows the scene, the operator's walk and ray casting; sensors/ turns what the world gives
# into the exact bytes each device puts on its wire; camera/ renders the lens images; scenes/ holds
# the scene files (data, not code).
add_library(armap_sim_common INTERFACE)
target_include_directories(armap_sim_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
add_subdirectory(world)
add_subdirectory(sensors)
add_subdirectory(camera)   # the lens images and their true depth
add_subdirectory(scan)     # one whole session written as a capture bundle
