# The paper's figure 7 on a simulated bundle + its odometry run: odometry only, pose graph only,
# + point-to-plane, + mount estimation, scored against the simulator's ground truth
# (core/global_opt/README.md has the table and how to rerun it).
add_executable(global_opt_eval global_opt_eval.cpp odometry_run.cpp)
target_link_libraries(global_opt_eval PRIVATE armap_warnings armap_bench_odometry_folder armap_global_opt armap_submap armap_gicp armap_eval
                      armap_io armap_config armap_bundle armap_odometry armap_drivers_bundle_input nlohmann_json::nlohmann_json)
# The IMU's mount against the horizontal lidar (core/global_opt imu_mount) on a bundle + trajectory,
# scored against the simulator's true extrinsics, with the ATE before and after the correction.
add_executable(imu_mount_eval imu_mount_eval.cpp)
target_link_libraries(imu_mount_eval PRIVATE armap_warnings armap_global_opt armap_eval armap_config
                      armap_drivers_bundle_input)
