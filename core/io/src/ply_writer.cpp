#include "armap/io/ply.hpp"
#include "cloud_writer.hpp"

namespace armap::io {

void write_ply(const std::string& path, const PointCloud& c, PlyFormat format) {
  detail::CloudOutput out(path, c);
  std::string& h = out.text();
  h += "ply\nformat ";
  h += format == PlyFormat::kAscii             ? "ascii"
       : format == PlyFormat::kBinaryBigEndian ? "binary_big_endian"
                                               : "binary_little_endian";
  h += " 1.0\ncomment written by armap\n";
  if (const std::string stamp = out.stamp_comment(); !stamp.empty()) h += "comment " + stamp + "\n";
  h += "element vertex " + std::to_string(c.size()) + "\n";
  for (const detail::CloudColumn& column : out.columns()) {
    h += "property ";
    h += detail::ply_type_name(column.type);
    h += ' ';
    h += column.ply_name;
    h += '\n';
  }
  h += "end_header\n";
  out.write_points_and_close(format == PlyFormat::kAscii, format == PlyFormat::kBinaryBigEndian);
}

}  // namespace armap::io
