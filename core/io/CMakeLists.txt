# armap_io: the file formats of a capture bundle and of the mapper's products (capture-bundle.md):
# pcap + Ethernet/IPv4/UDP frames, candump logs, raw Xbus streams, TUM trajectories, PLY, PCD.
# liblzf (Debian's liblzf-dev, found in the top CMakeLists.txt) packs and expands PCL's binary_compressed PCD;
# libpng (libpng-dev) encodes the PNG pictures and reads and writes 16-bit depth images; libjpeg-turbo
# (libjpeg62-turbo-dev) the lens images.
armap_library(armap_io
  SOURCES
    src/io_error.cpp
    src/file_handle.cpp
    src/dropped_tail.cpp
    src/durable_file.cpp
    src/buffered_reader.cpp
    src/pcap_reader.cpp
    src/pcap_writer.cpp
    src/udp_frame.cpp
    src/candump_line.cpp
    src/candump_reader.cpp
    src/candump_writer.cpp
    src/xbus_message.cpp
    src/xbus_framer.cpp
    src/xbus_file_reader.cpp
    src/tum_reader.cpp
    src/tum_writer.cpp
    src/point_cloud.cpp
    src/cloud_fields.cpp
    src/cloud_writer.cpp
    src/ply_reader.cpp
    src/ply_writer.cpp
    src/pcd_reader.cpp
    src/pcd_writer.cpp
    src/kitti_bin.cpp
    src/kitti_rings.cpp
    src/png_writer.cpp
    src/png_reader.cpp
    src/jpeg_writer.cpp
    src/jpeg_reader.cpp
    src/scan_spool.cpp
    src/colmap_text.cpp
  DEPS armap_core Eigen3::Eigen
  PRIVATE_DEPS liblzf::liblzf PNG::PNG JPEG::JPEG)
