# armap-map end to end on simulated bundles: the products, their formats, and the bad inputs of
# issue 10 (truncated tail, a lidar gone for a stretch, no IMU, no lidar data, a missing bundle).
armap_tool_test(test_tools_map_e2e SOURCES map_e2e_test.cpp DEPS armap_io armap_eval TIMEOUT 1500)
# The thread pool armap-map hands the odometry's correspondence search to.
armap_test(test_tools_map_worker_pool SOURCES worker_pool_test.cpp ${PROJECT_SOURCE_DIR}/tools/armap-map/worker_pool.cpp
           DEPS armap_core)
target_include_directories(test_tools_map_worker_pool PRIVATE ${PROJECT_SOURCE_DIR}/tools/armap-map)
# The AR Map folder in a real browser (headless Chromium; skipped without it) and its depth maps
# against the simulator's true depth.
add_test(NAME ar_map_report_browser
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ar_map_browser_test.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/ar_map_browser)
set_tests_properties(ar_map_report_browser PROPERTIES LABELS e2e TIMEOUT 900 SKIP_RETURN_CODE 77)
