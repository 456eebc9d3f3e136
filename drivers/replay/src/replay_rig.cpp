#include "armap/replay/replay_rig.hpp"

#include <filesystem>

namespace armap::replay {

config::RigConfig loopback_rig(config::RigConfig rig) {
  for (std::size_t i = 0; i < rig.lidars.size(); ++i) {
    rig.lidars[i].lidar_ip = "127.0.1." + std::to_string(i + 1);
    rig.lidars[i].host_ip = "127.0.0.1";
  }
  return rig;
}

DaemonRigPaths daemon_rig_paths(const std::string& run_dir, const std::string& record_dir, long pid) {
  namespace fs = std::filesystem;
  DaemonRigPaths p;
  p.imu_link = (fs::path(run_dir) / "armap-imu").string();
  p.can_address = "@armap-can-" + std::to_string(pid);
  p.time_server_address = "@armap-ts-" + std::to_string(pid);
  p.camera_directory = (fs::path(run_dir) / "camera-stage").string();
  fs::path record = fs::absolute(record_dir).lexically_normal();
  if (!record.has_filename()) record = record.parent_path();  // "DIR/" names DIR too
  p.bundle_root = record.parent_path().string();
  return p;
}

config::RigConfig daemon_rig(config::RigConfig rig, const DaemonRigPaths& paths) {
  rig.imu.device = paths.imu_link;
  rig.time_server.transport = config::CanTransportKind::kUnix;
  rig.time_server.unix_address = paths.can_address;
  rig.time_server.unix_peer_address = paths.time_server_address;
  rig.camera.backend = config::CameraBackendKind::kDirectory;
  rig.camera.directory = paths.camera_directory;
  rig.daemon.bundle_root = paths.bundle_root;
  return rig;
}

}  // namespace armap::replay
