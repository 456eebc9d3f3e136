# armap-eval: ATE / drift / RPE of an estimated TUM trajectory against ground truth.
armap_tool(armap-eval SOURCES main.cpp report.cpp sharpness_command.cpp DEPS armap_eval armap_io nlohmann_json::nlohmann_json)
