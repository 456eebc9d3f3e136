# Our files in the tools people open them with (tests/interop/README.md): PCL's command-line tools
# and Open3D (Debian's pcl-tools, python3-open3d) on every kind of cloud armap writes. Debian's own
# python3, so its dist-packages (open3d, numpy) are the ones imported. Exit 77 = skipped: only when
# the tool under test is not installed.
foreach(_tool pcl open3d)
  add_test(NAME test_interop_${_tool}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cloud_interop_test.py ${_tool} ${PROJECT_BINARY_DIR}/tools)
  set_tests_properties(test_interop_${_tool} PROPERTIES
    LABELS "e2e;interop" TIMEOUT 600 SKIP_RETURN_CODE 77
    ENVIRONMENT "ARMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()

# Fast DDS reading the daemon's state from Cyclone DDS (optional: needs libfastrtps-dev and fastddsgen).
add_subdirectory(fastdds)
