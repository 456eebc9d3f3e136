#include "armap/xsens/device_info.hpp"

#include "armap/io/byte_order.hpp"

namespace armap::xsens {

std::optional<std::uint32_t> parse_device_id(std::span<const std::uint8_t> p) {
  if (p.size() == 4) return io::load_be32(p.data());
  if (p.size() == 8) return io::load_be32(p.data() + 4);
  return std::nullopt;
}

std::optional<FirmwareRevision> parse_firmware_revision(std::span<const std::uint8_t> p) {
  if (p.size() != 3 && p.size() != 11) return std::nullopt;
  FirmwareRevision f;
  f.major = p[0];
  f.minor = p[1];
  f.revision = p[2];
  if (p.size() == 11) {
    f.build = io::load_be32(p.data() + 3);
    f.svn = io::load_be32(p.data() + 7);
  }
  return f;
}

std::string FirmwareRevision::text() const {
  std::string s = std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(revision);
  if (build) s += " build " + std::to_string(*build);
  if (svn) s += " rev " + std::to_string(*svn);
  return s;
}

}  // namespace armap::xsens
