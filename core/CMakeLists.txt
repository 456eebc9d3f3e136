# core/: pure, deterministic algorithms and the file formats the whole project shares.
# No threads, no sockets. Each subfolder is one static library.
add_subdirectory(types)    # armap_core: time, SE(3), points, scans, IMU samples, capture events
add_subdirectory(io)       # armap_io: pcap, candump, Xbus stream, TUM, PLY, PCD
add_subdirectory(config)   # armap_config: the rig file (firmware_config/rig.yaml) loader
add_subdirectory(bundle)   # armap_bundle: capture bundle reader, writer, manifest, checker
# Issue 4 (odometry). Guarded while the folders are being written; plain add_subdirectory once in.
foreach(_armap_dir clock features registration odometry eval)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_armap_dir}/CMakeLists.txt)
    add_subdirectory(${_armap_dir})
  endif()
endforeach()
