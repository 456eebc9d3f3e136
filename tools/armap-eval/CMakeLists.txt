# armap-eval: ATE / drift / RPE of an estimated TUM trajectory against ground truth; a map's error and
# completeness (map), and a whole mapping run (BUNDLE DIR: map, ghosts, mounts, loops).
armap_tool(armap-eval
  SOURCES main.cpp report.cpp sharpness_command.cpp map_command.cpp map_evaluation.cpp map_pictures.cpp
          visible_fallback.cpp run_evaluation.cpp
  DEPS armap_eval armap_io armap_render armap_config armap_stable_map armap_mapping nlohmann_json::nlohmann_json)
