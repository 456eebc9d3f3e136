// PCL's PCD point clouds (v0.7), the format most lidar tools and test vectors use.
#pragma once

#include <string>

#include "armap/io/point_cloud.hpp"

namespace armap::io {

// kBinaryCompressed: PCL's LZF-packed, field-major data (what pcl::io::savePCDFileBinaryCompressed
// writes), a third to a half of kBinary's size for maps; PCL, Open3D and CloudCompare read it.
enum class PcdFormat { kBinary, kAscii, kBinaryCompressed };

// VERSION .7, FIELDS x y z [normal_x normal_y normal_z] [intensity] [ring] [observations] [t] with
// SIZE/TYPE/COUNT (float, uint16 ring, uint32 observations, float t), WIDTH = POINTS = size,
// HEIGHT 1, identity VIEWPOINT.
void write_pcd(const std::string& path, const PointCloud& cloud, PcdFormat format = PcdFormat::kBinary);

// Reads DATA ascii and binary files with any field order, sizes and counts; unknown fields (rgb,
// padding "_", nebula's return_type/azimuth/...) and fields with COUNT > 1 are skipped. Field names
// as in cloud_fields (x y z, normal_x.., intensity, ring/channel, float t/time/timestamp).
// binary_compressed is expanded with liblzf, its sizes checked before allocating. Data shorter than POINTS is an IoError
// saying how many points were complete.
PointCloud read_pcd(const std::string& path);

}  // namespace armap::io
