// The rigs a replay derives from the bundle's (or --rig's):
//   - loopback_rig: the lidars moved onto the loopback (lidar i at 127.0.1.<i+1>, every host_ip
//     127.0.0.1; ports unchanged), for where no network namespace may be made (EPERM) and for
//     --loopback-rig. 127.0.0.0/8 is local on every Linux host, so nothing has to be configured.
//   - daemon_rig: what --with-daemon starts armapd with: the IMU at a pty link in the run's private
//     folder, the time server on UNIX datagram sockets unique to this run, the camera reading a
//     staging folder the replayer fills, recordings below the --record folder's parent.
//     Everything else (addresses, calibration, thread priorities, mlockall) is the rig's own: the
//     daemon logs what the system refuses and carries on.
#pragma once

#include <string>

#include "armap/config/rig_config.hpp"

namespace armap::replay {

config::RigConfig loopback_rig(config::RigConfig rig);

struct DaemonRigPaths {
  std::string imu_link;           // imu.device: the emulator's pty link
  std::string can_address;        // time_server.unix_address, the daemon's end ("@armap-can-<pid>")
  std::string time_server_address;  // time_server.unix_peer_address, the replayer's end ("@armap-ts-<pid>")
  std::string camera_directory;   // camera.directory (backend directory)
  std::string bundle_root;        // daemon.bundle_root
};

// Paths for a run whose private folder is `run_dir`, recording into `record_dir`, for process `pid`.
DaemonRigPaths daemon_rig_paths(const std::string& run_dir, const std::string& record_dir, long pid);

config::RigConfig daemon_rig(config::RigConfig rig, const DaemonRigPaths& paths);

}  // namespace armap::replay
