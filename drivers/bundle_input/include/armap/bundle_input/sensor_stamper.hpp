// The TST timeline of rig.md, built from the time server's frames, and the IMU samples stamped on
// it: the one place where "a pulse frame" and "an MTData2 message answering pulse n" become TST.
// BundleSensorReader feeds it from can.log and imu.xbus (pulses paired by BundleReader); the
// daemon's pipeline feeds it live (pulses paired by clock::LivePulsePairing). Same code, same
// stamps, so an online pose and an offline one of the same bundle share one clock.
//
//   time-server frame -> decode_ts_frame -> PpsOffsetResolver (on_pps / on_imu_pulse)
//                                        -> PulseTstTable: pulse TST by unwrapped sequence
//   MTData2 sample answering pulse seq -> TST of that pulse -> ImuSampleClock::stamp
//                                       -> gyro, accel, orientation into the base (rig.imu.T_base_imu)
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <optional>

#include <Eigen/Geometry>

#include "armap/bundle/imu_pulse_pairing.hpp"
#include "armap/clock/imu_sample_clock.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/types/imu_sample.hpp"
#include "armap/bundle_input/pulse_tst_table.hpp"
#include "armap/timeserver/pps_offset_tst.hpp"
#include "armap/timeserver/ts_frame_kind.hpp"
#include "armap/timeserver/ts_messages.hpp"

namespace armap::bundle_input {

struct CanInputStats {
  std::uint64_t frames = 0, decode_errors = 0, pps = 0, pulses = 0, pulses_undated = 0, other = 0;
};

// What became of IMU samples handed to stamp_imu() (the counts before parsing are the caller's).
struct ImuStampStats {
  std::uint64_t undated = 0;            // its pulse has no TST (before the first TS_PPS)
  std::uint64_t pulse_by_sequence = 0;  // pulse frame lost: TST from a dated neighbour
  std::uint64_t stamped = 0;            // given a TST
  std::uint64_t repeats = 0;            // same sample as the previous message (not emitted)
  std::uint64_t rejected = 0;           // the clock refused its pulse TST (not after the previous)
};

struct CanFrameOutcome {
  bool decoded = false;
  timeserver::TsMessage message;
  std::optional<std::uint64_t> pulse_seq;  // TS_IMU_PULSE: unwrapped from the first pulse seen
  std::optional<TstUs> pulse_tst_us;       // TS_IMU_PULSE: its TST, once a PPS dated it
};

class SensorStamper {
 public:
  SensorStamper(const config::RigConfig& rig, clock::ImuSampleClockParams imu_clock);

  // One frame of the time-server bus (either direction; only ts -> host frames change anything).
  CanFrameOutcome on_can_frame(const struct can_frame& frame, HostNs host_ns);
  // An IMU sample parsed from the MTData2 message that answered pulse `pulse_seq` (unwrapped as
  // on_can_frame unwraps): TST-stamped and in the base frame, or nullopt (counted in imu_stats()).
  std::optional<ImuSample> stamp_imu(ImuSample sample, std::uint64_t pulse_seq);

  // TST of an event `us_since_pps` after a PPS, received at host_ns (TS_CAM_FIRED).
  std::optional<TstUs> resolve(std::uint32_t us_since_pps, HostNs host_ns) const {
    return pps_.resolve(us_since_pps, host_ns);
  }
  double imu_stamp_uncertainty_us() const { return imu_clock_.uncertainty_us(); }
  const CanInputStats& can_stats() const { return can_; }
  const ImuStampStats& imu_stats() const { return imu_; }
  const clock::ImuClockStats& imu_clock_stats() const { return imu_clock_.stats(); }
  const timeserver::PpsOffsetStats& pps_stats() const { return pps_.stats(); }
  const timeserver::PpsAnchor& anchor() const { return pps_.anchor(); }

 private:
  timeserver::TsIds ids_;
  timeserver::PpsOffsetResolver pps_;
  bundle::CounterUnwrapper pulse_seq_unwrap_{32};
  PulseTstTable pulse_tst_;
  clock::ImuSampleClock imu_clock_;
  Eigen::Quaterniond q_base_imu_;
  CanInputStats can_;
  ImuStampStats imu_;
};

}  // namespace armap::bundle_input
