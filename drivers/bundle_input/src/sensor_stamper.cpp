#include "armap/bundle_input/sensor_stamper.hpp"

#include <variant>

#include "armap/timeserver/ts_codec.hpp"

namespace armap::bundle_input {

SensorStamper::SensorStamper(const config::RigConfig& rig, clock::ImuSampleClockParams imu_clock)
    : ids_(rig.time_server.ids),
      pps_(rig.time_server.imu_pulse_hz),
      pulse_tst_(rig.time_server.imu_pulse_hz),
      imu_clock_([&] {
        imu_clock.sample_time_fine_hz = static_cast<double>(rig.imu.sample_time_fine_hz);
        return imu_clock;
      }()),
      q_base_imu_(rig.imu.T_base_imu.rotation()) {}

CanFrameOutcome SensorStamper::on_can_frame(const struct can_frame& frame, HostNs host_ns) {
  ++can_.frames;
  CanFrameOutcome out;
  const timeserver::TsDecodeResult d = timeserver::decode_ts_frame(frame, ids_);
  if (!d.ok()) {
    ++can_.decode_errors;
    return out;
  }
  out.decoded = true;
  out.message = d.message;
  if (const auto* pps = std::get_if<timeserver::PpsEvent>(&d.message)) {
    ++can_.pps;
    pps_.on_pps(*pps, host_ns);
  } else if (const auto* pulse = std::get_if<timeserver::ImuPulseEvent>(&d.message)) {
    ++can_.pulses;
    // Unwrapped from the first pulse the way BundleReader's pairing counts (imu_pulse_pairing.hpp).
    const std::uint64_t seq = pulse_seq_unwrap_.unwrap(pulse->sequence);
    out.pulse_seq = seq;
    if (const auto tst = pps_.on_imu_pulse(*pulse, host_ns)) {
      pulse_tst_.add(seq, *tst);
      out.pulse_tst_us = *tst;
    } else {
      ++can_.pulses_undated;
    }
  } else {
    ++can_.other;
  }
  return out;
}

std::optional<ImuSample> SensorStamper::stamp_imu(ImuSample sample, std::uint64_t pulse_seq) {
  const auto pulse = pulse_tst_.tst_of(pulse_seq);
  if (!pulse) {
    ++imu_.undated;
    return std::nullopt;
  }
  if (!pulse->dated) ++imu_.pulse_by_sequence;
  const std::uint64_t repeats_before = imu_clock_.stats().repeats;
  const auto tst = imu_clock_.stamp(pulse->tst_us, sample.sample_time_fine);
  if (!tst) {
    if (imu_clock_.stats().repeats > repeats_before) {
      ++imu_.repeats;
    } else {
      ++imu_.rejected;
    }
    return std::nullopt;
  }
  sample.tst_us = *tst;
  // The IMU's vectors into the base frame; the AHRS orientation R_earth_imu becomes R_earth_base.
  // No lever arm: rig.md puts the base origin at the IMU (T_base_imu's translation is 0 there).
  sample.gyro_rad_s = q_base_imu_ * sample.gyro_rad_s;
  sample.accel_m_s2 = q_base_imu_ * sample.accel_m_s2;
  sample.orientation = (sample.orientation * q_base_imu_.conjugate()).normalized();
  ++imu_.stamped;
  return sample;
}

}  // namespace armap::bundle_input
