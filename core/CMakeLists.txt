# core/: pure, deterministic algorithms and the file formats the whole project shares.
# No threads, no sockets. Each subfolder is one static library.
add_subdirectory(types)    # armap_core: time, SE(3), points, scans, IMU samples, capture events
add_subdirectory(io)       # armap_io: pcap, candump, Xbus stream, TUM, PLY, PCD
add_subdirectory(config)   # armap_config: the rig file (firmware_config/rig.yaml) loader
add_subdirectory(bundle)   # armap_bundle: capture bundle reader, writer, manifest, checker
add_subdirectory(clock)         # armap_clock: TST stamps for the IMU's samples (SendLatest pulses + SampleTimeFine)
add_subdirectory(features)      # armap_features: edge/planar features per ring (paper eq. 1-4)
add_subdirectory(registration)  # armap_registration: local feature map, point-to-line/plane scan-to-map
add_subdirectory(gicp)          # armap_gicp: voxel grid, k-d tree, GICP between submaps (loop closure)
add_subdirectory(odometry)      # armap_odometry: de-skew, prior, health: the lidar-inertial odometry
add_subdirectory(eval)          # armap_eval: ATE/RPE against ground truth (Umeyama)
add_subdirectory(submap)        # armap_submap: submaps of consecutive sweeps, loop-closure candidates
add_subdirectory(loop)          # armap_loop: loop-closure registration, verification, pairwise consistency, loops.json
add_subdirectory(stable_map)    # armap_stable_map: map fusion (stitch, LOAM eq. 8, stable map eq. 9-10) and its evaluation
add_subdirectory(global_opt)      # armap_global_opt: pose graph + point-to-plane + mount estimation in Ceres (paper eq. 5-7)
add_subdirectory(render)        # armap_render: top views, histograms, colour maps (the PNG pictures)
add_subdirectory(mesh)          # armap_mesh: Poisson mesh (Open3D), its trimming and PLY, Embree rays, depth maps
add_subdirectory(mapping)       # armap_mapping: sweep poses from optimised submaps, ray origins, the map cloud
