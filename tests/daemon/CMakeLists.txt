# armap_daemon_dds (daemon/dds/README.md). Every test that opens DDS runs in a network namespace
# of its own (run_in_netns.sh): only a loopback, so nothing reaches the LAN and two test runs on
# this shared machine never see each other's daemons.

# armap_dds_test(NAME SOURCES ... [DEPS ...] [TIMEOUT S] [MULTICAST]): armap_test's GTest binary,
# run by ctest through run_in_netns.sh (MULTICAST: with multicast on its loopback). Label "dds".
function(armap_dds_test name)
  cmake_parse_arguments(ARG "MULTICAST" "TIMEOUT" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE armap_warnings GTest::gtest GTest::gtest_main ${ARG_DEPS})
  set(_netns ${PROJECT_SOURCE_DIR}/tests/daemon/run_in_netns.sh)
  if(ARG_MULTICAST)
    list(APPEND _netns --multicast)
  endif()
  add_test(NAME ${name} COMMAND ${_netns} $<TARGET_FILE:${name}>)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "dds"
    ENVIRONMENT "ARMAP_SOURCE_DIR=${PROJECT_SOURCE_DIR};ARMAP_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()

# Units without DDS traffic.
armap_test(test_dds_fields SOURCES fields_test.cpp DEPS armap_daemon_dds LABELS dds)
armap_test(test_dds_command_ledger SOURCES command_ledger_test.cpp DEPS armap_daemon_dds LABELS dds)
# The wrapper and the bridge against Cyclone, in one process.
armap_dds_test(test_dds_wrapper SOURCES dds_wrapper_test.cpp DEPS armap_daemon_dds)
armap_dds_test(test_dds_bridge SOURCES dds_bridge_test.cpp DEPS armap_daemon_dds)

# dds_fake_daemon: armapd's DDS side without sensors, for the pad, RTT and interop tests.
add_executable(dds_fake_daemon dds_fake_daemon.cpp fake_rig.cpp)
target_link_libraries(dds_fake_daemon PRIVATE armap_warnings armap_daemon_dds armap_tool_common)
target_include_directories(dds_fake_daemon PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Command -> result round trips between two processes (the figure in daemon/dds/README.md).
armap_dds_test(test_dds_command_rtt SOURCES command_rtt_test.cpp DEPS armap_daemon_dds armap_test_support)
target_include_directories(test_dds_command_rtt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_dds_command_rtt PRIVATE DDS_FAKE_DAEMON_EXE="$<TARGET_FILE:dds_fake_daemon>")
add_dependencies(test_dds_command_rtt dds_fake_daemon)
