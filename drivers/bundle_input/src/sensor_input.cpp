#include "armap/bundle_input/sensor_input.hpp"

#include <filesystem>
#include <stdexcept>

#include "armap/bundle_input/lidar_recording.hpp"

namespace armap::bundle_input {

SensorInput::SensorInput(const std::string& path, const SensorInputOptions& options) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file or folder");
  if (std::filesystem::is_directory(path)) {
    BundleInputOptions in;
    in.rig_path = options.rig_path;
    in.allow_nominal_angles = options.allow_nominal_angles;
    bundle_ = std::make_unique<BundleSensorReader>(path, in);
    return;
  }
  const config::RigConfig rig = pcap_rig(options.rig_path);
  if (!options.lidar_id.empty()) {
    pcap_lidar_index_ = rig.lidar_index(options.lidar_id);
    if (pcap_lidar_index_ < 0)
      throw std::runtime_error("--lidar " + options.lidar_id + ": no such lidar in " + rig.source_name);
  }
  PcapScanOptions in;
  in.lidar_index = pcap_lidar_index_;
  in.overrides = {options.msop_port, options.difop_port, options.cut_deg};
  in.allow_nominal_angles = options.allow_nominal_angles;
  pcap_ = std::make_unique<PcapScanReader>(path, rig, in);
}

const config::RigConfig& SensorInput::rig() const { return pcap_ ? pcap_->rig() : bundle_->rig(); }

bool SensorInput::next(SensorEvent& out) { return pcap_ ? pcap_->next(out) : bundle_->next(out); }

std::string SensorInput::clock_warning() const {
  if (!pcap_) return {};
  const auto status = pcap_->stream().clock_status();
  if (status.state != robosense::LidarClockState::kNotSynced) return {};
  return "lidar clock not synced (" + robosense::describe(status) +
         "): trajectory.tum is in the lidar's free-running time, not TST";
}

std::vector<std::string> SensorInput::input_notices() const {
  if (pcap_) {
    const io::DroppedTail& tail = pcap_->stats().tail;
    if (tail.empty()) return {};
    return {"dropped " + io::describe(tail, "record")};
  }
  std::vector<std::string> out = bundle_->warnings();
  for (const std::string& t : bundle_->dropped_tails()) out.push_back("dropped " + t);
  return out;
}

double SensorInput::progress() const { return pcap_ ? pcap_->progress() : bundle_->progress(); }

}  // namespace armap::bundle_input
