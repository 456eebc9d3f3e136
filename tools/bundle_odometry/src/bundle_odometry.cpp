#include "armap/tools/bundle_odometry.hpp"

namespace armap::tools {

BundleOdometryOptions BundleOdometry::adjusted(BundleOdometryOptions options, const bundle_input::SensorInput& reader) {
  if (reader.is_pcap()) {
    // One lidar, no IMU: the odometry runs on that lidar's rotations alone.
    options.params.use_imu = false;
    options.params.lidar_mask = 1u << reader.pcap_lidar_index();
  }
  return options;
}

BundleOdometry::BundleOdometry(BundleOdometryOptions options)
    : reader_(options.input, options.sensors),
      options_(adjusted(std::move(options), reader_)),
      front_(reader_.rig(), options_.params) {
  front_.odometry().set_observer(&timer_);
}

std::uint64_t BundleOdometry::run(const std::function<void(odometry::OdometryResult&)>& on_sweep,
                                  const std::function<void(double)>& progress, const InputObservers& observers) {
  odometry::OdometryResult result;
  std::uint64_t sweeps = 0;
  auto drain = [&] {
    bool any = false;
    for (;;) {
      timer_.begin_sweep();
      if (!front_.poll(result)) break;
      timer_.end_sweep();
      on_sweep(result);
      ++sweeps;
      any = true;
    }
    return any;
  };
  bundle_input::SensorEvent event;
  while (reader_.next(event)) {
    using Kind = bundle_input::SensorEvent::Kind;
    if (event.kind == Kind::kScan) {
      front_.add_scan(std::move(event.scan));
    } else if (event.kind == Kind::kImu) {
      if (observers.imu && options_.params.use_imu) observers.imu(event.imu);
      front_.add_imu(event.imu);
    } else if (event.kind == Kind::kCapture && observers.capture) {
      observers.capture(event.capture);
    }
    if (drain() && progress) progress(reader_.progress());
  }
  front_.finish();
  drain();
  if (progress) progress(1.0);
  return sweeps;
}

}  // namespace armap::tools
