cmake_minimum_required(VERSION 3.25)
# C is enabled on purpose: Debian's PCL config pulls VTK, which needs MPI's C target, and
# Cyclone DDS's idlc generates C sources.
project(armap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ArmapOptions)
include(ArmapTargets)

enable_testing()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
find_package(embree 3 REQUIRED)
find_package(liblzf REQUIRED)  # PCL's binary_compressed PCD (core/io)

add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(sim)
add_subdirectory(tools)
if(ARMAP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ARMAP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
