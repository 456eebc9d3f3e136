#include "armap/xsens/session_config.hpp"

#include <stdexcept>

namespace armap::xsens {

Mti3SessionConfig session_config_from_rig(const config::ImuConfig& imu) {
  Mti3SessionConfig c;
  c.device_path = imu.device;
  c.baud = imu.baud;
  if (imu.outputs.size() > kMaxOutputEntries) {
    throw std::invalid_argument("imu.outputs: " + std::to_string(imu.outputs.size()) +
                                " entries, the MTi accepts at most 32");
  }
  for (const auto& o : imu.outputs) c.outputs.entries[c.outputs.count++] = {o.data_id, o.rate_hz};
  c.sync = sync_setting_from_rig(imu.sync.function, imu.sync.line, imu.sync.polarity, imu.sync.delay_us);
  return c;
}

}  // namespace armap::xsens
