# align() on a local map of ~60k features with 1,000-6,000 scan features; k-NN cost per query by hash
# cell size; insert + crop per scan. The synthetic scenes are the tests' (compiled in, no test target needed).
add_executable(registration_bench registration_bench.cpp ${PROJECT_SOURCE_DIR}/tests/core/registration/synthetic_scene.cpp)
target_include_directories(registration_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/registration)
target_link_libraries(registration_bench PRIVATE armap_warnings armap_registration benchmark::benchmark)
