# A second DDS vendor reading the daemon's state: Fast DDS (Debian's libfastrtps-dev) with C++
# types that fastddsgen makes from the same proto/armap.idl at build time, against
# dds_fake_daemon on Cyclone. Optional: without Fast DDS or fastddsgen the test is not built
# and configure says so (scripts/install-deps.sh installs both, so CI always has them).
find_package(fastrtps QUIET)
find_package(fastcdr QUIET)
find_program(ARMAP_FASTDDSGEN fastddsgen)
if(NOT fastrtps_FOUND OR NOT fastcdr_FOUND OR NOT ARMAP_FASTDDSGEN)
  message(STATUS "Fast DDS interop test (test_interop_fastdds_state) not built: it needs libfastrtps-dev, "
                 "libfastcdr-dev and fastddsgen (scripts/install-deps.sh)")
  return()
endif()

set(_gen ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen)
set(_gen_files ${_gen}/armap.cxx ${_gen}/armap.h ${_gen}/armapPubSubTypes.cxx ${_gen}/armapPubSubTypes.h)
add_custom_command(
  OUTPUT ${_gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND ${ARMAP_FASTDDSGEN} -replace -d ${_gen} ${PROJECT_SOURCE_DIR}/proto/armap.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/armap.idl
  COMMENT "fastddsgen: Fast DDS types from proto/armap.idl"
  VERBATIM)
# The generated code is not ours to keep warning-free: its own library, its headers SYSTEM.
add_library(armap_fastdds_types STATIC ${_gen}/armap.cxx ${_gen}/armapPubSubTypes.cxx)
target_include_directories(armap_fastdds_types SYSTEM PUBLIC ${_gen})
target_link_libraries(armap_fastdds_types PUBLIC fastrtps fastcdr)

add_executable(fastdds_state_reader fastdds_state_reader.cpp)
target_link_libraries(fastdds_state_reader PRIVATE armap_warnings armap_fastdds_types nlohmann_json::nlohmann_json)

add_test(NAME test_interop_fastdds_state
  COMMAND ${PROJECT_SOURCE_DIR}/tests/daemon/run_in_netns.sh --multicast /usr/bin/python3
          ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_state_test.py $<TARGET_FILE:dds_fake_daemon>
          $<TARGET_FILE:fastdds_state_reader>)
set_tests_properties(test_interop_fastdds_state PROPERTIES LABELS "dds;interop" TIMEOUT 120)
