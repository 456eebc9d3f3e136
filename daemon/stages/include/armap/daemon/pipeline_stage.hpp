// The pipeline thread: the three input rings (lidar datagrams, IMU samples, time-server frames)
// merged by host receive time, so everything is handled in arrival order, as BundleSensorReader
// does from a recording:
//
//   datagram -> LidarDatagramRouter -> Rs16Stream -> Scan ----------------------> OdometryFrontEnd
//   CAN frame -> SensorStamper (PPS, pulses: the TST timeline) -> LivePulsePairing     ^
//   IMU sample -> LivePulsePairing (which pulse it answers) -> SensorStamper (TST) -----+
//   OdometryFrontEnd.poll -> PoseItem (DDS thread), PreviewItem (decimated map points)
//
// The time-server pulses also feed a host-TST model (clock::HostTstModel): an unsynced lidar's
// receive times go through it onto the TST timeline, and each pose carries the host instant its
// sweep's last point was measured, for the latency from measurement to pose.
//
// A lidar whose MSOP header time is not TST (never synced, or far from the time server's clock at
// the datagram's receive time) is flagged, and its scans are stamped from the host receive time on
// the TST timeline instead, so the odometry still gets a consistent clock.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "armap/bundle_input/lidar_datagram_router.hpp"
#include "armap/bundle_input/sensor_stamper.hpp"
#include "armap/clock/host_tst_model.hpp"
#include "armap/clock/live_pulse_pairing.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/daemon/daemon_health.hpp"
#include "armap/daemon/daemon_rings.hpp"
#include "armap/daemon/mount_solve_thread.hpp"
#include "armap/net/datagram.hpp"
#include "armap/odometry/odometry_front_end.hpp"
#include "armap/odometry/tilted_coverage.hpp"

namespace armap::daemon {

struct PipelineOptions {
  // How far a lidar's header clock may be from the time server's before it counts as unsynced.
  // The TST estimate from host time is good to a few ms; 0.5 s catches a lidar on its own clock
  // (2017 after power-up) or one that lost GPRMC, without false alarms from host jitter.
  double unsynced_after_s = 0.5;
  // Guidance thresholds (docs/daemon.md): de-skew assumes smooth motion within a 0.1 s rotation;
  // past a fast walk or a quick turn the residual motion blur exceeds the map's ~2 cm.
  double too_fast_m_s = 2.0;
  double too_fast_yaw_rad_s = 1.5;
  // NOT_COVERED_BY_TILTED: raised when more than this share of the floor around the operator is
  // not covered by the tilted lidar, cleared below the lower one (no flicker at the edge).
  double uncovered_raise = 0.5;
  double uncovered_clear = 0.25;
  // Called after each pose is pushed (the DDS thread's wake-up: it would otherwise see the pose
  // only at its next 10 ms turn). Once per sweep, off the packet path.
  std::function<void()> on_pose;
};

class PipelineStage {
 public:
  PipelineStage(const config::RigConfig& rig, std::span<const net::UdpBinding> bindings, DaemonRings& rings,
                DaemonHealth& health, PipelineOptions options = {});

  void run(const std::atomic<bool>& stop);
  // Handles whatever waits in the rings (one pass); false when they were all empty.
  bool drain_once();

 private:
  void on_datagram(const LidarDatagramItem& item);
  void on_can(const CanFrameItem& item);
  void on_imu(const ImuSampleItem& item);
  void take_scans(std::size_t lidar);
  // The lidar's header clock against the time server's, from an MSOP packet the decoder accepted.
  void note_header_clock(std::size_t lidar, const LidarDatagramItem& item);
  TstUs tst_at(HostNs host_ns) const;  // a host time on the time server's timeline
  void poll_odometry();
  void publish(const odometry::OdometryResult& r);

  config::RigConfig rig_;
  DaemonRings& rings_;
  DaemonHealth& health_;
  PipelineOptions options_;
  bundle_input::LidarDatagramRouter router_;
  bundle_input::SensorStamper stamper_;
  clock::LivePulsePairing pairing_;
  clock::HostTstModel host_tst_;  // the host clock on the TST timeline: fallback stamps, latency figures
  MountSolveThread mount_solver_;  // before front_end_: it must outlive the solve the odometry started
  odometry::OdometryFrontEnd front_end_;
  net::DatagramBatch one_datagram_{1, LidarDatagramItem::kCapacity};
  Scan scan_;
  std::size_t points_per_rotation_ = 0;
  odometry::OdometryResult result_;
  std::optional<odometry::TiltedCoverage> tilted_coverage_;  // none on a rig without a tilted lidar
  bool tilted_uncovered_ = false;
  std::uint64_t sweeps_ = 0;
  HostNs newest_datagram_host_ns_ = 0;
  std::vector<bool> warned_unsynced_;
  std::vector<std::optional<TstUs>> header_offset_us_;  // per lidar: newest packet's header - TST of receipt
  std::vector<std::uint64_t> msop_accepted_seen_;        // per lidar: Rs16Counters::msop_accepted so far
  bool have_previous_pose_ = false;
  TstUs previous_tst_us_ = 0;
  double previous_yaw_ = 0;
};

}  // namespace armap::daemon
