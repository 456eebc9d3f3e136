#include "armap/io/ply.hpp"
#include "cloud_writer.hpp"

namespace armap::io {

void write_ply(const std::string& path, const PointCloud& c, PlyFormat format) {
  detail::CloudOutput out(path, c);
  const bool normals = !c.normals.empty();
  const bool intensity = !c.intensity.empty();
  const bool ring = !c.ring.empty();
  const bool time = !c.time_s.empty();
  std::string& h = out.text();
  h += "ply\nformat ";
  h += format == PlyFormat::kAscii             ? "ascii"
       : format == PlyFormat::kBinaryBigEndian ? "binary_big_endian"
                                               : "binary_little_endian";
  h += " 1.0\ncomment written by armap\nelement vertex " + std::to_string(c.size()) + "\n";
  h += "property float x\nproperty float y\nproperty float z\n";
  if (normals) h += "property float nx\nproperty float ny\nproperty float nz\n";
  if (intensity) h += "property float intensity\n";
  if (ring) h += "property ushort ring\n";
  if (time) h += "property double t\n";
  h += "end_header\n";

  const bool big = format == PlyFormat::kBinaryBigEndian;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (format == PlyFormat::kAscii) {
      std::string& s = out.text();
      auto put = [&](auto v, bool first = false) {
        if (!first) s.push_back(' ');
        detail::append_shortest(s, v);
      };
      put(c.points[i].x(), true);
      put(c.points[i].y());
      put(c.points[i].z());
      if (normals) {
        put(c.normals[i].x());
        put(c.normals[i].y());
        put(c.normals[i].z());
      }
      if (intensity) put(c.intensity[i]);
      if (ring) put(c.ring[i]);
      if (time) put(c.time_s[i]);
      s.push_back('\n');
    } else {
      for (int k = 0; k < 3; ++k) out.f32(c.points[i][k], big);
      if (normals) {
        for (int k = 0; k < 3; ++k) out.f32(c.normals[i][k], big);
      }
      if (intensity) out.f32(c.intensity[i], big);
      if (ring) out.u16(c.ring[i], big);
      if (time) out.f64(c.time_s[i], big);
    }
    out.maybe_flush();
  }
  out.close();
}

}  // namespace armap::io
