#include "armap/mesh/triangle_mesh.hpp"

#include <cstring>

#include "armap/io/durable_file.hpp"

namespace armap::mesh {
namespace {

template <typename T>
void append(std::string& out, const T& value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // the host is little-endian (x86-64, aarch64), as the format says
  out.append(bytes, sizeof(T));
}

}  // namespace

std::string mesh_problem(const TriangleMesh& m) {
  if (!m.normals.empty() && m.normals.size() != m.vertices.size()) {
    return std::to_string(m.normals.size()) + " normals for " + std::to_string(m.vertices.size()) + " vertices";
  }
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    if (!m.vertices[i].allFinite()) return "vertex " + std::to_string(i) + " is not finite";
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    for (const std::uint32_t v : m.triangles[t]) {
      if (v >= m.vertices.size()) {
        return "triangle " + std::to_string(t) + " names vertex " + std::to_string(v) + " of " + std::to_string(m.vertices.size());
      }
    }
  }
  return "";
}

void write_mesh_ply(const std::string& path, const TriangleMesh& m) {
  if (const std::string problem = mesh_problem(m); !problem.empty()) throw MeshError(path + ": " + problem);
  const bool normals = !m.normals.empty();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by armap\nelement vertex " +
                    std::to_string(m.vertices.size()) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "element face " + std::to_string(m.triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + m.vertices.size() * (normals ? 24 : 12) + m.triangles.size() * 13);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) append(out, m.vertices[i][k]);
    if (normals) {
      for (int k = 0; k < 3; ++k) append(out, m.normals[i][k]);
    }
  }
  for (const auto& t : m.triangles) {
    append(out, std::uint8_t{3});
    for (const std::uint32_t v : t) append(out, static_cast<std::int32_t>(v));
  }
  io::write_file_durably(path, out);
}

}  // namespace armap::mesh
