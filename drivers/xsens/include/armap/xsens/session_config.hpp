// What the MTi-3 session configures and how patiently (rig.md "IMU behaviour"; the figures behind
// the defaults: drivers/xsens/README.md "Session timing").
#pragma once

#include <chrono>
#include <string>

#include "armap/config/rig_config.hpp"
#include "armap/xsens/output_configuration.hpp"
#include "armap/xsens/sync_settings.hpp"

namespace armap::xsens {

struct Mti3SessionConfig {
  std::string device_path = "/dev/armap-imu";
  int baud = 115200;
  OutputConfiguration outputs;
  SyncSetting sync;
  std::chrono::milliseconds ack_timeout{300};          // each request waits this long for MID + 1
  int attempts = 3;                                    // sends of a request before it fails
  std::chrono::milliseconds reopen_backoff_min{100};   // first wait before reopening; doubled per failure
  std::chrono::milliseconds reopen_backoff_max{5000};  // the doubling's cap
  std::chrono::milliseconds path_check_period{250};    // how often the device path is checked
  std::chrono::milliseconds data_timeout{1000};        // measuring but silent this long: kNoData, once
};

// From the rig file's imu section: device, baud, outputs (data id, rate) and sync words.
// Throws std::invalid_argument for more than 32 outputs or sync words the MTi-3 cannot do.
Mti3SessionConfig session_config_from_rig(const config::ImuConfig& imu);

}  // namespace armap::xsens
