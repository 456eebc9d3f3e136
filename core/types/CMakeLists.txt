armap_library(armap_core
  SOURCES src/pose.cpp src/time.cpp src/capture_event.cpp src/kannala_brandt.cpp
  DEPS Eigen3::Eigen)
