#include "armap/io/pcd.hpp"
#include "cloud_writer.hpp"

namespace armap::io {

void write_pcd(const std::string& path, const PointCloud& c, PcdFormat format) {
  detail::CloudOutput out(path, c);
  const bool normals = !c.normals.empty();
  const bool intensity = !c.intensity.empty();
  const bool ring = !c.ring.empty();
  const bool time = !c.time_s.empty();
  std::string fields = "x y z", sizes = "4 4 4", types = "F F F", counts = "1 1 1";
  auto add = [&](const char* name, const char* size, const char* type) {
    fields += std::string(" ") + name;
    sizes += std::string(" ") + size;
    types += std::string(" ") + type;
    counts += " 1";
  };
  if (normals) {
    add("normal_x", "4", "F");
    add("normal_y", "4", "F");
    add("normal_z", "4", "F");
  }
  if (intensity) add("intensity", "4", "F");
  if (ring) add("ring", "2", "U");
  if (time) add("t", "8", "F");
  const std::string n = std::to_string(c.size());
  std::string& h = out.text();
  h += "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";
  h += "FIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " + counts + "\n";
  h += "WIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\n";
  h += format == PcdFormat::kAscii ? "DATA ascii\n" : "DATA binary\n";

  // PCD binary data is the packed little-endian record per point, fields in FIELDS order.
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (format == PcdFormat::kAscii) {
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
      for (int k = 0; k < 3; ++k) out.f32(c.points[i][k], false);
      if (normals) {
        for (int k = 0; k < 3; ++k) out.f32(c.normals[i][k], false);
      }
      if (intensity) out.f32(c.intensity[i], false);
      if (ring) out.u16(c.ring[i], false);
      if (time) out.f64(c.time_s[i], false);
    }
    out.maybe_flush();
  }
  out.close();
}

}  // namespace armap::io
