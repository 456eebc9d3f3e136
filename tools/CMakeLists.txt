# tools/: thin front ends (arguments, progress, output) over the libraries.
if(TARGET armap_sim_scan)  # TEMPORARY guard
  armap_tool(armap-sim SOURCES armap-sim/main.cpp DEPS armap_sim_scan)
endif()
if(TARGET armap_bundle)  # TEMPORARY guard
  armap_tool(armap-bundle SOURCES armap-bundle/main.cpp DEPS armap_bundle)
endif()
