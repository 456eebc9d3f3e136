armap_library(armap_core
  SOURCES src/pose.cpp src/time.cpp src/capture_event.cpp
  DEPS Eigen3::Eigen)
