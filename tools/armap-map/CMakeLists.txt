armap_tool(armap-map SOURCES main.cpp mapping_run.cpp incremental_loops.cpp map_summary.cpp stage_clock.cpp worker_pool.cpp
  DEPS armap_bundle_odometry armap_mapping armap_submap armap_loop armap_global_opt armap_stable_map armap_render
       armap_mesh armap_io nlohmann_json::nlohmann_json)
