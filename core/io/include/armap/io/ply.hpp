// PLY point clouds (ground_truth/map.ply; meshes and maps exported for CloudCompare/MeshLab).
#pragma once

#include <string>

#include "armap/io/point_cloud.hpp"

namespace armap::io {

enum class PlyFormat { kBinaryLittleEndian, kBinaryBigEndian, kAscii };

// Vertex properties, in this order: float x y z, [float nx ny nz], [float intensity],
// [ushort ring], [uint observations], [float t]. Only the cloud's present fields are written.
// IoError for an inconsistent cloud (see point_cloud_problem) or a write failure.
void write_ply(const std::string& path, const PointCloud& cloud, PlyFormat format = PlyFormat::kBinaryLittleEndian);

// Reads the vertex element of an ascii, binary_little_endian or binary_big_endian file: any
// property order and scalar type (char..double, int8..float64), list properties and unknown
// properties skipped, other elements before or after the vertices skipped. Field names as in
// cloud_fields (x y z, nx/normal_x.., intensity, ring/channel, float t/time/timestamp).
// A bad header is an IoError "file:LINE: ..."; vertex data shorter than the header promises is an
// IoError saying how many vertices were complete (a PLY file is written whole, never appended, so
// a short one is corrupt, not a tail).
PointCloud read_ply(const std::string& path);

}  // namespace armap::io
