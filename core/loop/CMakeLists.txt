# armap_loop: registration and verification of loop-closure candidates between submaps (paper IV-C,
# issue 10): GICP from the odometry's guess, a verdict from several signals, pairwise consistency
# between the accepted loops, and loops.json.
armap_library(armap_loop
  SOURCES src/candidate.cpp src/drift_model.cpp src/surface_agreement.cpp src/ambiguity.cpp src/verifier.cpp
          src/pairwise_consistency.cpp src/loops_json.cpp
  DEPS armap_core armap_gicp armap_submap nlohmann_json::nlohmann_json)
