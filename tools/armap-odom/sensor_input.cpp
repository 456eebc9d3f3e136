#include "sensor_input.hpp"

#include <filesystem>
#include <stdexcept>

#include "armap/config/rig_config.hpp"
#include "armap/config/shipped_files.hpp"

namespace armap::tools {

SensorInput::SensorInput(const std::string& path, const SensorInputOptions& options) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file or folder");
  if (std::filesystem::is_directory(path)) {
    bundle_input::BundleInputOptions in;
    in.rig_path = options.rig_path;
    in.allow_nominal_angles = options.allow_nominal_angles;
    bundle_ = std::make_unique<bundle_input::BundleSensorReader>(path, in);
    return;
  }
  const std::string rig_path = options.rig_path.empty() ? config::default_rig_path() : options.rig_path;
  const config::RigConfig rig = config::load_rig_config(rig_path);
  if (!options.lidar_id.empty()) {
    pcap_lidar_index_ = -1;
    for (std::size_t i = 0; i < rig.lidars.size(); ++i) {
      if (rig.lidars[i].id == options.lidar_id) pcap_lidar_index_ = static_cast<int>(i);
    }
    if (pcap_lidar_index_ < 0)
      throw std::runtime_error("--lidar " + options.lidar_id + ": no such lidar in " + rig_path);
  }
  bundle_input::PcapScanOptions in;
  in.lidar_index = pcap_lidar_index_;
  in.msop_port = options.msop_port;
  in.difop_port = options.difop_port;
  in.allow_nominal_angles = options.allow_nominal_angles;
  pcap_ = std::make_unique<bundle_input::PcapScanReader>(path, rig, in);
}

const config::RigConfig& SensorInput::rig() const { return pcap_ ? pcap_->rig() : bundle_->rig(); }

bool SensorInput::next(bundle_input::SensorEvent& out) { return pcap_ ? pcap_->next(out) : bundle_->next(out); }

std::string SensorInput::clock_warning() const {
  if (!pcap_) return {};
  const auto status = pcap_->stream().clock_status();
  if (status.state != robosense::LidarClockState::kNotSynced) return {};
  return "lidar clock not synced (" + robosense::describe(status) +
         "): trajectory.tum is in the lidar's free-running time, not TST";
}

double SensorInput::progress() const { return pcap_ ? pcap_->progress() : bundle_->progress(); }

}  // namespace armap::tools
