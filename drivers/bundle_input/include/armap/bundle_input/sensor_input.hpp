// Where a tool's samples come from: a capture bundle (lidars, IMU stamped from the CAN pulses) or
// a bare pcap of one lidar (no IMU: what third-party recordings usually are), opened by one rule
// (open_lidar_recording's) with the user's overrides of that lidar.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "armap/bundle_input/bundle_sensor_reader.hpp"
#include "armap/bundle_input/pcap_scan_reader.hpp"

namespace armap::bundle_input {

struct SensorInputOptions {
  std::string rig_path;                 // bundle: overrides the manifest's rig; pcap: the rig file
  std::string lidar_id;                 // pcap: which rig lidar recorded it (default: the first)
  int msop_port = -1, difop_port = -1;  // pcap: ports the unit was configured with (-1: the rig's)
  double cut_deg = -1;                  // pcap: scan cut azimuth (negative: the rig's)
  bool allow_nominal_angles = false;
};

class SensorInput {
 public:
  // std::runtime_error for a missing path or an unknown lidar id; the readers' errors otherwise.
  SensorInput(const std::string& path, const SensorInputOptions& options);

  bool is_pcap() const { return pcap_ != nullptr; }
  int pcap_lidar_index() const { return pcap_lidar_index_; }
  const config::RigConfig& rig() const;
  bool next(SensorEvent& out);
  double progress() const;
  // pcap input whose lidar never synced its clock: stamps are the lidar's own time, not TST (the
  // trajectory is still consistent, but cannot be matched with other sensors). Empty otherwise.
  std::string clock_warning() const;
  // What the readers tolerated or dropped (manifest under --rig, capture log, stream tails), one
  // sentence each; complete once next() returned false.
  std::vector<std::string> input_notices() const;

 private:
  std::unique_ptr<BundleSensorReader> bundle_;
  std::unique_ptr<PcapScanReader> pcap_;
  int pcap_lidar_index_ = 0;
};

}  // namespace armap::bundle_input
