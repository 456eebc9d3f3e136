#include "armap/daemon/pipeline_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

#include "armap/daemon/host_clock.hpp"
#include "armap/robosense/rs_timestamp.hpp"

namespace armap::daemon {
namespace {

// The lidar whose spin axis leans most from the base's z (rig.md: lidar_t, 25 deg), if any leans
// more than 10 deg.
int tilted_lidar_index(const config::RigConfig& rig) {
  int best = -1;
  double best_angle = 10.0 * M_PI / 180.0;
  for (std::size_t i = 0; i < rig.lidars.size(); ++i) {
    const Eigen::Vector3d axis = rig.lidars[i].T_base_lidar.rotation() * Eigen::Vector3d::UnitZ();
    const double angle = std::acos(std::clamp(axis.z(), -1.0, 1.0));
    if (angle > best_angle) {
      best_angle = angle;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

PipelineStage::PipelineStage(const config::RigConfig& rig, std::span<const net::UdpBinding> bindings,
                             DaemonRings& rings, DaemonHealth& health, PipelineOptions options)
    : rig_(rig),
      rings_(rings),
      health_(health),
      options_(options),
      router_(rig, bindings),
      stamper_(rig, clock::ImuSampleClockParams{}),
      pairing_([&] {
        clock::LivePulsePairingParams p;
        p.pulse_period_ns = 1'000'000'000 / rig.time_server.imu_pulse_hz;
        return p;
      }()),
      front_end_(rig),
      warned_unsynced_(rig.lidars.size(), false),
      header_offset_us_(rig.lidars.size()),
      msop_accepted_seen_(rig.lidars.size(), 0) {
  front_end_.odometry().set_mount_solve_runner(&mount_solver_);
  if (const int tilted = tilted_lidar_index(rig); tilted >= 0) tilted_coverage_.emplace(static_cast<std::uint8_t>(tilted));
  // rig.md: ~750.8 packets/s of 384 returns at 600 rpm, twice that in dual-return mode; 10 %
  // headroom for a rotation cut a little late.
  for (const config::LidarConfig& l : rig.lidars) {
    const double returns = l.return_mode == config::ReturnMode::kDual ? 2.0 : 1.0;
    const double points = 1.1 * 384.0 * 750.8 * 60.0 / l.rpm * returns;
    points_per_rotation_ = std::max(points_per_rotation_, static_cast<std::size_t>(points));
  }
  scan_.points.reserve(points_per_rotation_);
}

void PipelineStage::on_datagram(const LidarDatagramItem& item) {
  // The router takes a net::Datagram; a one-slot batch gives it one over a copy of the bytes.
  one_datagram_.clear();
  net::Datagram& d = one_datagram_.slot(0);
  std::memcpy(one_datagram_.slot_data(0), item.bytes.data(), item.size);
  d.host_ns = item.host_ns;
  d.src = item.src;
  d.dst = item.dst;
  d.binding = item.binding;
  d.size = item.size;
  d.wire_size = item.size;
  one_datagram_.commit(1);
  newest_datagram_host_ns_ = item.host_ns;
  const int lidar = router_.route(one_datagram_[0]).lidar;
  if (lidar < 0) return;
  const auto l = static_cast<std::size_t>(lidar);
  const robosense::Rs16Counters& c = router_.stream(l).counters();
  PipelineHealth& h = health_.pipeline;
  h.lost_packets[l].store(c.lost_packets, std::memory_order_relaxed);  // per datagram: the pad hears of a loss at once
  h.bad_packets[l].store(c.msop_rejected_total() + c.difop_rejected_total(), std::memory_order_relaxed);
  h.duplicate_packets[l].store(c.duplicate_packets, std::memory_order_relaxed);
  h.reordered_packets[l].store(c.reordered_packets, std::memory_order_relaxed);
  if (c.msop_accepted != msop_accepted_seen_[l]) {  // this datagram: an MSOP packet the decoder took
    msop_accepted_seen_[l] = c.msop_accepted;
    note_header_clock(l, item);
  }
  take_scans(l);
}

void PipelineStage::note_header_clock(std::size_t lidar, const LidarDatagramItem& item) {
  // The header clock against the time server's, per packet: its header time against the TST of its
  // receive time (the packet's own age, ~1 ms, is far inside the tolerance). Per packet, not per
  // scan: a scan is closed by a later packet (the reorder window, a gap of datagrams dropped while
  // the pipeline was behind), whose receive time says nothing about when that scan ended.
  robosense::RsTimestamp header;
  if (stamper_.anchor().host_ns == 0 || !robosense::parse_rs_timestamp(item.bytes.data() + 20, header)) return;
  header_offset_us_[lidar] = header.tst_us - tst_at(item.host_ns);
}

TstUs PipelineStage::tst_at(HostNs host_ns) const {
  // The model takes out the host's drift and the frames' jitter; before its first second, the
  // newest time-server frame and the host time since (also while the model restarts after a step).
  const timeserver::PpsAnchor& a = stamper_.anchor();
  return host_tst_.settled() ? host_tst_.to_tst(host_ns) : a.tst_us() + (host_ns - a.host_ns) / 1000;
}

void PipelineStage::take_scans(std::size_t lidar) {
  robosense::Rs16Stream& stream = router_.stream(lidar);
  while (stream.scans_ready() > 0) {
    robosense::ScanInfo info;
    if (!stream.take_scan(scan_, &info)) break;
    scan_.lidar_id = static_cast<std::uint8_t>(lidar);
    bump(health_.pipeline.scans[lidar]);
    const bool have_timeline = stamper_.anchor().host_ns != 0;
    const robosense::LidarClockStatus clock = stream.clock_status();
    LidarSyncState sync = LidarSyncState::kUnknown;
    if (clock.state == robosense::LidarClockState::kNotSynced) sync = LidarSyncState::kUnsynced;
    if (have_timeline && header_offset_us_[lidar]) {
      const TstUs off_us = *header_offset_us_[lidar];
      const double off_s = static_cast<double>(off_us) * 1e-6;
      if (std::abs(off_s) > options_.unsynced_after_s) {
        sync = LidarSyncState::kUnsynced;
        if (!warned_unsynced_[lidar]) {
          rings_.pipeline_notices.post(NoticeLevel::kWarning,
                                       "lidar %s: header clock %.3f s from the time server's (not synced to PPS "
                                       "and GPRMC?): its scans are stamped from host receive times until it syncs",
                                       rig_.lidars[lidar].id.c_str(), off_s);
          warned_unsynced_[lidar] = true;
        }
        // Fallback: the receive times on the TST timeline (the scan moved by its packets' offset).
        // Coarser (host jitter, ms), but one clock.
        scan_.stamp_tst_us -= off_us;
        bump(health_.pipeline.restamped_scans[lidar]);
      } else if (sync != LidarSyncState::kUnsynced) {
        sync = LidarSyncState::kSynced;
        warned_unsynced_[lidar] = false;
      }
    }
    health_.pipeline.lidar_sync[lidar].store(static_cast<int>(sync), std::memory_order_relaxed);
    // A lidar on its own clock before the timeline exists has no usable stamp: the odometry needs
    // one clock for lidar and IMU.
    if (sync == LidarSyncState::kUnsynced && !have_timeline) continue;
    front_end_.add_scan(std::move(scan_));
    // The next rotation's buffer, sized once here (per rotation), so the decoder never grows it
    // packet by packet: take_scan swaps it in.
    scan_ = Scan{};
    scan_.points.reserve(points_per_rotation_);
  }
}

void PipelineStage::on_can(const CanFrameItem& item) {
  if (item.sent_by_host) return;
  const bundle_input::CanFrameOutcome out = stamper_.on_can_frame(item.frame, item.host_ns);
  if (out.pulse_seq) pairing_.on_pulse(*out.pulse_seq, item.host_ns);
  if (out.pulse_tst_us) {
    host_tst_.add(item.host_ns, *out.pulse_tst_us);
    const clock::HostTstModelStats& s = host_tst_.stats();
    PipelineHealth& h = health_.pipeline;
    h.host_tst_drift_ppb.store(std::llround(host_tst_.drift_ppm() * 1e3), std::memory_order_relaxed);
    h.host_tst_residual_ns.store(static_cast<std::uint64_t>(host_tst_.residual_rms_us() * 1e3),
                                 std::memory_order_relaxed);
    h.host_tst_resets.store(s.resets, std::memory_order_relaxed);
    h.host_tst_outliers.store(s.outliers, std::memory_order_relaxed);
  }
}

void PipelineStage::on_imu(const ImuSampleItem& item) {
  const auto seq = pairing_.pair(item.sample.packet_counter, item.host_ns);
  if (!seq) {
    bump(health_.pipeline.imu_unpaired);
    return;
  }
  ImuSample sample = item.sample;
  sample.host_ns = item.host_ns;
  if (const auto stamped = stamper_.stamp_imu(sample, *seq)) {
    bump(health_.pipeline.imu_stamped);
    health_.pipeline.imu_stamp_uncertainty_ns.store(
        static_cast<std::uint64_t>(stamper_.imu_stamp_uncertainty_us() * 1000.0), std::memory_order_relaxed);
    front_end_.add_imu(*stamped);
  }
}

void PipelineStage::publish(const odometry::OdometryResult& r) {
  PipelineHealth& h = health_.pipeline;
  bump(h.sweeps);
  if (r.health == odometry::Health::kLost) bump(h.lost);
  if (r.health == odometry::Health::kDegraded) bump(h.degraded);
  const bool degenerate = (r.flags & odometry::kFlagDegenerate) != 0;
  if (degenerate) bump(h.degenerate);
  h.degenerate_now.store(degenerate ? 1 : 0, std::memory_order_relaxed);
  h.tilted_missing.store(rig_.lidars.size() > 1 && r.lidars < static_cast<int>(rig_.lidars.size()) ? 1 : 0,
                         std::memory_order_relaxed);
  if (tilted_coverage_ && r.health != odometry::Health::kLost) {
    tilted_coverage_->add_sweep(r.deskewed, r.T_map_base);
    const double share = tilted_coverage_->uncovered_share(r.T_map_base.translation());
    if (share > options_.uncovered_raise) tilted_uncovered_ = true;
    if (share < options_.uncovered_clear) tilted_uncovered_ = false;
    h.tilted_uncovered_permille.store(static_cast<std::uint64_t>(std::lround(share * 1000.0)), std::memory_order_relaxed);
    h.tilted_uncovered.store(tilted_uncovered_ ? 1 : 0, std::memory_order_relaxed);
  }

  const Eigen::Matrix3d R = r.T_map_base.rotation().toRotationMatrix();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  double yaw_rate = 0;
  if (have_previous_pose_ && r.stamp_tst_us > previous_tst_us_) {
    double dyaw = yaw - previous_yaw_;
    dyaw = std::remainder(dyaw, 2.0 * M_PI);
    yaw_rate = dyaw / (static_cast<double>(r.stamp_tst_us - previous_tst_us_) * 1e-6);
  }
  have_previous_pose_ = true;
  previous_tst_us_ = r.stamp_tst_us;
  previous_yaw_ = yaw;
  const double speed = r.velocity_m_s.norm();
  const bool too_fast = speed > options_.too_fast_m_s || std::abs(yaw_rate) > options_.too_fast_yaw_rad_s;
  h.walking_too_fast.store(too_fast ? 1 : 0, std::memory_order_relaxed);

  const bool pushed = rings_.poses.try_emplace_with([&](PoseItem& p) {
    p.sweep = sweeps_;
    p.tst_us = r.stamp_tst_us;
    p.position = r.T_map_base.translation();
    p.orientation = r.T_map_base.rotation().normalized();
    p.health = static_cast<std::uint8_t>(r.health);
    p.flags = r.flags;
    p.speed_m_s = speed;
    p.yaw_rate_rad_s = yaw_rate;
    p.last_packet_host_ns = newest_datagram_host_ns_;
    // The lead lidar's last point of the sweep: half a rotation after the reference (its middle).
    p.measured_host_ns = host_tst_.to_host(r.stamp_tst_us + odometry::rotation_period_us(rig_) / 2);
    p.done_host_ns = realtime_ns();
  });
  if (!pushed) bump(h.pose_drops);
  if (options_.on_pose) options_.on_pose();

  // A preview of what this sweep added: every k-th de-skewed point, in the map frame.
  const std::size_t n = r.deskewed.points.size();
  if (n > 0) {
    const bool sent = rings_.previews.try_emplace_with([&](PreviewItem& p) {
      p.tst_us = r.stamp_tst_us;
      const std::size_t step = std::max<std::size_t>(1, n / PreviewItem::kCapacity + 1);
      std::size_t count = 0;
      for (std::size_t i = 0; i < n && count < PreviewItem::kCapacity; i += step, ++count) {
        const LidarPoint& pt = r.deskewed.points[i];
        const Eigen::Vector3d q = r.T_map_base * Eigen::Vector3d(pt.x, pt.y, pt.z);
        p.xyz[3 * count] = static_cast<float>(q.x());
        p.xyz[3 * count + 1] = static_cast<float>(q.y());
        p.xyz[3 * count + 2] = static_cast<float>(q.z());
      }
      p.count = static_cast<std::uint16_t>(count);
    });
    if (!sent) bump(h.preview_drops);
  }
  ++sweeps_;
}

void PipelineStage::poll_odometry() {
  while (front_end_.poll(result_)) publish(result_);
}

bool PipelineStage::drain_once() {
  bool any = false;
  // Merge by host receive time: take the oldest head of the three rings each time.
  for (;;) {
    LidarDatagramItem* lidar = rings_.lidar_to_pipeline.front();
    CanFrameItem* can = rings_.can_to_pipeline.front();
    ImuSampleItem* imu = rings_.imu_to_pipeline.front();
    constexpr HostNs kNone = std::numeric_limits<HostNs>::max();
    const HostNs tl = lidar ? lidar->host_ns : kNone, tc = can ? can->host_ns : kNone, ti = imu ? imu->host_ns : kNone;
    if (tl == kNone && tc == kNone && ti == kNone) break;
    any = true;
    // On equal times CAN first, then IMU, then lidar: BundleSensorReader's order.
    if (tc <= ti && tc <= tl) {
      on_can(*can);
      rings_.can_to_pipeline.pop();
    } else if (ti <= tl) {
      on_imu(*imu);
      rings_.imu_to_pipeline.pop();
    } else {
      on_datagram(*lidar);
      rings_.lidar_to_pipeline.pop();
    }
    poll_odometry();
  }
  return any;
}

void PipelineStage::run(const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    bump(health_.pipeline.heartbeat);
    // Nothing waiting: sleep briefly rather than spin (a 2-core machine runs the odometry here
    // too). 1 ms keeps the added latency under the 30 ms budget by far.
    if (!drain_once()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  drain_once();
}

}  // namespace armap::daemon
