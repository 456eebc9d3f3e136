// A triangle mesh of the map (mesh.ply): vertices with normals, triangles as vertex indices.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace armap::mesh {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;  // m, map frame
  std::vector<Eigen::Vector3f> normals;   // one per vertex, or none
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// What went wrong making or using a mesh (too few points, no normals, a bad index).
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "" when the mesh is consistent, else what is wrong with it (normals not one per vertex, a
// triangle index out of range, a non-finite vertex).
std::string mesh_problem(const TriangleMesh& mesh);

// Binary little-endian PLY: float x y z [nx ny nz] per vertex, uchar-counted int vertex_indices
// per face: what CloudCompare, MeshLab, Open3D and Blender read. Written to PATH.tmp, fsynced and
// renamed, so a crash leaves the old file or the new one. MeshError for an inconsistent mesh,
// std::runtime_error naming the file for a write failure.
void write_mesh_ply(const std::string& path, const TriangleMesh& mesh);

}  // namespace armap::mesh
