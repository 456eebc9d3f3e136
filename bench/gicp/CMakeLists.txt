# GICP on two overlapping submaps ray cast in the simulated office (preprocess + align, one core),
# beside PCL's pcl::GeneralizedIterativeClosestPoint on the same clouds. PCL is found here only, so
# the rest of the build never pays for it (its config pulls VTK); without it the bench is built
# without the PCL rows.
find_package(PCL 1.13 QUIET COMPONENTS common kdtree registration filters)
add_executable(gicp_bench gicp_bench.cpp submap_pair.cpp)
target_link_libraries(gicp_bench PRIVATE armap_warnings armap_gicp armap_sim_world armap_sim_sensors benchmark::benchmark)
if(PCL_FOUND)
  # PCL's headers are not ours: included as system headers so the warning flags stay on our code.
  target_include_directories(gicp_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(gicp_bench PRIVATE ARMAP_WITH_PCL ${PCL_DEFINITIONS})
  target_link_libraries(gicp_bench PRIVATE ${PCL_LIBRARIES})
  # GCC 12 reports -Warray-bounds inside Eigen's Umeyama (an SSE load of a 3-float vector), which
  # PCL's registration templates instantiate in this file; a false positive, and not our code.
  set_source_files_properties(gicp_bench.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
else()
  message(STATUS "gicp_bench: PCL 1.13 (common, kdtree, registration, filters) not found: built without the PCL GICP rows "
                 "(apt-get install libpcl-dev)")
endif()
