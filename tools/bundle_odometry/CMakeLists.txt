# armap_bundle_odometry: the odometry over a bundle, sweep by sweep, and its stage timer: what
# armap-odom and armap-map share (front-end glue over drivers/bundle_input and core/odometry).
armap_library(armap_bundle_odometry
  SOURCES src/bundle_odometry.cpp src/stage_timer.cpp
  DEPS armap_odometry armap_drivers_bundle_input)
