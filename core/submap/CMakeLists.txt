# armap_submap: the odometry's sweeps cut into submaps (paper IV-C) and the loop-closure candidates
# between them.
armap_library(armap_submap
  SOURCES src/submap_builder.cpp src/loop_candidates.cpp
  DEPS armap_core armap_io armap_odometry)
