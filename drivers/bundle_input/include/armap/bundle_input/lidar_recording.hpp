// Opening a lidar recording the way every tool takes one: a capture bundle folder or a bare pcap,
// with the rig that describes it and what the user overrides of one lidar (its ports, its cut).
#pragma once

#include <string>

#include "armap/config/rig_config.hpp"

namespace armap::bundle_input {

struct LidarRecording {
  std::string pcap_path;  // the bundle's lidar.pcap, or the pcap itself
  config::RigConfig rig;
  bool is_bundle = false;
  std::vector<std::string> warnings;  // the bundle reader's (a manifest ignored because of --rig, ...)
};

// A bundle folder (rig from its manifest unless `rig_path`; BundleReader's rule and errors) or a
// pcap file (rig from pcap_rig(rig_path)). std::runtime_error when `path` does not exist.
LidarRecording open_lidar_recording(const std::string& path, const std::string& rig_path);

// The rig of a bare pcap, which carries none: `rig_path`, or config::default_rig_path() if empty.
config::RigConfig pcap_rig(const std::string& rig_path);

// What a user may say about one lidar beyond the rig file.
struct LidarOverrides {
  int msop_port = -1;   // 1..65535: the MSOP port the unit sends to; -1: the rig's
  int difop_port = -1;  // 1..65535: the DIFOP port; -1: the rig's
  double cut_deg = -1;  // 0 <= A < 360: scan cut azimuth; negative: the rig's
};

// Applies `o` to rig.lidars[lidar]. std::invalid_argument for a lidar outside the rig, a port
// outside 1..65535, a cut of 360 or more, or MSOP and DIFOP on one port (nothing could tell the
// two streams apart).
void apply_lidar_overrides(config::RigConfig& rig, int lidar, const LidarOverrides& o);

}  // namespace armap::bundle_input
