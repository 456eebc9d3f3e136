#include "armap/daemon/daemon_rings.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace armap::daemon {
namespace {

std::size_t holding(double per_second, double seconds, std::size_t at_least) {
  const auto n = static_cast<std::size_t>(std::ceil(per_second * seconds));
  return std::bit_ceil(std::max(n, at_least));
}

}  // namespace

RingSizes ring_sizes_for(const config::RigConfig& rig) {
  RingSizes s;
  const double backlog = rig.daemon.recorder_backlog_s;
  double datagrams_per_s = 0;
  for (const config::LidarConfig& lidar : rig.lidars) {
    // 75 MSOP packets per rotation plus a DIFOP every 100 ms (rig.md "Rates and sizes").
    datagrams_per_s += 75.0 * lidar.rpm / 60.0 + 10.0;
  }
  s.lidar_to_recorder = holding(datagrams_per_s, backlog, 1024);
  // One read per message at most, one message per pulse.
  s.imu_to_recorder = holding(rig.time_server.imu_pulse_hz, backlog, 256);
  s.can_to_recorder = holding(rig.time_server.imu_pulse_hz + 3.0, backlog, 256);
  s.lidar_to_pipeline = holding(datagrams_per_s, 2.5, 1024);
  return s;
}

DaemonRings::DaemonRings(const RingSizes& sizes)
    : lidar_to_pipeline(sizes.lidar_to_pipeline),
      lidar_to_recorder(sizes.lidar_to_recorder),
      imu_to_pipeline(sizes.imu_to_pipeline),
      imu_to_recorder(sizes.imu_to_recorder),
      can_to_pipeline(sizes.can_to_pipeline),
      can_to_recorder(sizes.can_to_recorder),
      captures_to_recorder(sizes.captures),
      captures_to_dds(sizes.captures),
      capture_requests(sizes.capture_requests),
      poses(sizes.poses),
      previews(sizes.previews) {}

std::uint64_t recorder_backlog_permille(const DaemonRings& r) {
  const auto fill = [](std::size_t size, std::size_t capacity) { return size * 1000 / std::max<std::size_t>(capacity, 1); };
  return std::max({fill(r.lidar_to_recorder.size_approx(), r.lidar_to_recorder.capacity()),
                   fill(r.imu_to_recorder.size_approx(), r.imu_to_recorder.capacity()),
                   fill(r.can_to_recorder.size_approx(), r.can_to_recorder.capacity())});
}

}  // namespace armap::daemon
