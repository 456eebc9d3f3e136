// What the MTi-3 session configures and how patiently (rig.md "IMU behaviour").
#pragma once

#include <chrono>
#include <string>

#include "armap/config/rig_config.hpp"
#include "armap/drivers/xsens/output_configuration.hpp"
#include "armap/drivers/xsens/sync_settings.hpp"

namespace armap::xsens {

struct Mti3SessionConfig {
  std::string device_path = "/dev/armap-imu";
  int baud = 115200;
  OutputConfiguration outputs;
  SyncSetting sync;
  // Every request waits this long for MID + 1 and is sent `attempts` times in all. At 115200
  // bit/s a request and its answer take < 15 ms on the line; the MTi answers within a few ms.
  std::chrono::milliseconds ack_timeout{300};
  int attempts = 3;
  // Reopening after a failure or unplug: first wait, doubled per failed try, capped.
  std::chrono::milliseconds reopen_backoff_min{100};
  std::chrono::milliseconds reopen_backoff_max{5000};
  // How often the device path is checked (a replug may give the udev name to a new tty before
  // the old one reports a hangup).
  std::chrono::milliseconds path_check_period{250};
  // Measuring but silent for this long is reported (once per silence). With SendLatest the MTi-3
  // only talks when pulsed, so a silent IMU may mean the time server stopped; it is not a reason
  // to reopen the port.
  std::chrono::milliseconds data_timeout{1000};
};

// From the rig file's imu section: device, baud, outputs (data id, rate) and sync words.
// Throws std::invalid_argument for more than 32 outputs or sync words the MTi-3 cannot do.
Mti3SessionConfig session_config_from_rig(const config::ImuConfig& imu);

}  // namespace armap::xsens
