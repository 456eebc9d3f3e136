# tools/: thin front ends (arguments, progress, output) over the libraries; common/ is what they
# share (the command-line policy).
add_subdirectory(common)
add_subdirectory(bundle_odometry)
armap_tool(armap-sim SOURCES armap-sim/main.cpp DEPS armap_sim_scan)
armap_tool(armap-bundle SOURCES armap-bundle/main.cpp DEPS armap_bundle)
armap_tool(armap-mti3-emulator SOURCES armap-mti3-emulator/main.cpp DEPS armap_xsens_emulator)
armap_tool(armap-decode SOURCES armap-decode/main.cpp DEPS armap_drivers_bundle_input armap_io)
# Tools with several sources have a folder and a CMakeLists.txt of their own. Their build folders
# are named NAME.build so that every executable can land in <build>/tools/ beside the others.
foreach(_armap_tool armap-eval armap-odom armap-map armap-features armap-pad armap-replay)
  add_subdirectory(${_armap_tool} ${CMAKE_CURRENT_BINARY_DIR}/${_armap_tool}.build)
endforeach()
