// The odometry as the daemon and armap-odom drive it: raw rotations and IMU samples in, in the
// order they arrive; poses out once each sweep is settled and the IMU has covered it.
//
// Lidar rotations are complete ~0.1 s after their first point, IMU samples ~6 ms after they were
// taken (serial transfer), so a sweep usually waits a few ms for the IMU. If the IMU stops, a
// sweep waits at most `imu_wait_us` of lidar time (measured by the newest rotation's stamp, never
// by a wall clock, so replay is deterministic) and then runs without it, flagged kFlagNoImu.
#pragma once

#include <cstdint>
#include <deque>

#include "armap/odometry/lidar_odometry.hpp"

namespace armap::odometry {

struct FrontEndCounters {
  std::uint64_t scans_in = 0;
  std::uint64_t scans_masked = 0;  // from a lidar not enabled in lidar_mask
  std::uint64_t imu_in = 0;
  std::uint64_t sweeps_out = 0;
  std::uint64_t sweeps_without_imu = 0;
  std::uint64_t partial_sweeps_skipped = 0;  // primary rotation shorter than half a turn
};

// One rotation of the rig's (first) lidar, from its rpm.
TstUs rotation_period_us(const config::RigConfig& rig);

// A sweep whose lead rotation is under half a turn (a recording's first and last, a long packet
// loss) constrains the pose in only part of the view: the front end skips it (odometry_front_end.cpp).
inline bool under_half_a_turn(const Sweep& sweep, TstUs rotation_period_us) {
  return sweep.lead_span_us < rotation_period_us / 2;
}

class OdometryFrontEnd {
 public:
  OdometryFrontEnd(const config::RigConfig& rig, const OdometryParams& params = {});

  void add_scan(Scan scan);
  void add_imu(const ImuSample& sample);
  // Runs the next ready sweep into `out`; false if none is ready. After finish(), drains all.
  bool poll(OdometryResult& out);
  void finish() { finished_ = true; }

  LidarOdometry& odometry() { return odometry_; }
  const FrontEndCounters& counters() const { return counters_; }
  const SweepAssemblerCounters& assembler_counters() const { return assembler_.counters(); }

 private:
  OdometryParams params_;
  LidarOdometry odometry_;
  TstUs rotation_period_us_;
  SweepAssembler assembler_;
  std::deque<Sweep> ready_;
  TstUs newest_scan_tst_us_ = 0;
  bool finished_ = false;
  FrontEndCounters counters_;
};

}  // namespace armap::odometry
