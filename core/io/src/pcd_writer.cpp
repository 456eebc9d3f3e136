#include "armap/io/pcd.hpp"
#include "cloud_writer.hpp"

namespace armap::io {

void write_pcd(const std::string& path, const PointCloud& c, PcdFormat format) {
  detail::CloudOutput out(path, c);
  std::string fields, sizes, types, counts;
  for (const detail::CloudColumn& column : out.columns()) {
    const char* sep = fields.empty() ? "" : " ";
    fields += sep;
    fields += column.pcd_name;
    sizes += sep + std::to_string(detail::scalar_size(column.type));
    types += sep;
    types += detail::pcd_type_letter(column.type);
    counts += sep;
    counts += "1";
  }
  const std::string n = std::to_string(c.size());
  std::string& h = out.text();
  h += "# .PCD v0.7 - Point Cloud Data file format\n";
  // PCL reads comment lines anywhere in the header (and drops them when it rewrites a file).
  if (const std::string stamp = out.stamp_comment(); !stamp.empty()) h += "# " + stamp + "\n";
  h += "VERSION 0.7\n";
  h += "FIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " + counts + "\n";
  h += "WIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\n";
  h += format == PcdFormat::kAscii ? "DATA ascii\n"
       : format == PcdFormat::kBinaryCompressed ? "DATA binary_compressed\n"
                                                : "DATA binary\n";
  if (format == PcdFormat::kBinaryCompressed) {
    out.write_compressed_points_and_close();
  } else {
    // PCD binary data is the packed little-endian record per point, fields in FIELDS order.
    out.write_points_and_close(format == PcdFormat::kAscii, false);
  }
}

}  // namespace armap::io
