// The odometry over a capture bundle (or one lidar's bare pcap), sweep by sweep: decoding through
// the drivers, the IMU stamped from the CAN pulses, the front end, and the stage timer. What
// armap-odom and armap-map share; each tool decides what to do with a sweep.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "armap/bundle_input/sensor_input.hpp"
#include "armap/odometry/odometry_front_end.hpp"
#include "armap/odometry/odometry_result.hpp"
#include "armap/tools/stage_timer.hpp"
#include "armap/types/capture_event.hpp"
#include "armap/types/imu_sample.hpp"

namespace armap::tools {

// What a tool keeps of the input besides the sweeps (armap-map: the IMU samples for the IMU's
// mount, the captures for the lens poses); empty members are not called.
struct InputObservers {
  std::function<void(const ImuSample&)> imu;       // every sample the odometry is given
  std::function<void(const CaptureEvent&)> capture;
};

struct BundleOdometryOptions {
  std::string input;                          // a bundle folder or a pcap of one lidar
  bundle_input::SensorInputOptions sensors;   // rig file, lidar id of a pcap, ports
  odometry::OdometryParams params;
};

class BundleOdometry {
 public:
  // Opens the input (bundle_input's errors name the file); a pcap runs one lidar without IMU.
  explicit BundleOdometry(BundleOdometryOptions options);

  // Every sweep, in order, to on_sweep (which may move from it); then `progress` with the share
  // of the input read so far; the IMU samples and captures also to `observers`. Returns the
  // number of sweeps.
  std::uint64_t run(const std::function<void(odometry::OdometryResult&)>& on_sweep,
                    const std::function<void(double fraction)>& progress = {}, const InputObservers& observers = {});

  const bundle_input::SensorInput& input() const { return reader_; }
  odometry::OdometryFrontEnd& front_end() { return front_; }
  const odometry::OdometryParams& params() const { return options_.params; }
  const StageTimer& timer() const { return timer_; }

 private:
  static BundleOdometryOptions adjusted(BundleOdometryOptions options, const bundle_input::SensorInput& reader);

  bundle_input::SensorInput reader_;
  BundleOdometryOptions options_;
  odometry::OdometryFrontEnd front_;
  StageTimer timer_;
};

}  // namespace armap::tools
