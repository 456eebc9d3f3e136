#include "armap/bundle_input/lidar_recording.hpp"

#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/bundle_reader.hpp"
#include "armap/config/shipped_files.hpp"

namespace armap::bundle_input {

namespace {

std::uint16_t checked_port(int port, const char* what) {
  if (port < 1 || port > 65535) {
    throw std::invalid_argument(std::string(what) + " " + std::to_string(port) + ": expected a UDP port 1..65535");
  }
  return static_cast<std::uint16_t>(port);
}

}  // namespace

config::RigConfig pcap_rig(const std::string& rig_path) {
  return config::load_rig_config(rig_path.empty() ? config::default_rig_path() : rig_path);
}

LidarRecording open_lidar_recording(const std::string& path, const std::string& rig_path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file or folder");
  LidarRecording r;
  r.is_bundle = std::filesystem::is_directory(path);
  if (r.is_bundle) {
    bundle::BundleOpenOptions o;
    o.rig_path = rig_path;
    o.streams = 0;  // the manifest and rig only: lidar.pcap is read by the caller's packet source
    const bundle::BundleReader reader(path, o);
    r.rig = reader.rig();
    r.warnings = reader.warnings();
    r.pcap_path = (std::filesystem::path(path) / bundle::kLidarPcap).string();
  } else {
    r.rig = pcap_rig(rig_path);
    r.pcap_path = path;
  }
  return r;
}

void apply_lidar_overrides(config::RigConfig& rig, int lidar, const LidarOverrides& o) {
  if (lidar < 0 || static_cast<std::size_t>(lidar) >= rig.lidars.size()) {
    throw std::invalid_argument("lidar index " + std::to_string(lidar) + ": the rig " + rig.source_name + " has " +
                                std::to_string(rig.lidars.size()) + " lidars");
  }
  config::LidarConfig& l = rig.lidars[static_cast<std::size_t>(lidar)];
  if (o.msop_port != -1) l.msop_port = checked_port(o.msop_port, "MSOP port");
  if (o.difop_port != -1) l.difop_port = checked_port(o.difop_port, "DIFOP port");
  if (l.msop_port == l.difop_port) {
    throw std::invalid_argument(l.id + ": MSOP and DIFOP on one port (" + std::to_string(l.msop_port) + ")");
  }
  if (o.cut_deg >= 360)
    throw std::invalid_argument("scan cut " + std::to_string(o.cut_deg) + " deg: expected 0 <= A < 360");
  if (o.cut_deg >= 0) l.scan_cut_azimuth_rad = o.cut_deg * std::numbers::pi / 180.0;
}

}  // namespace armap::bundle_input
