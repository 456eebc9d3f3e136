#include "armap/timeserver/pps_offset_tst.hpp"

namespace armap::timeserver {
namespace {

// Floor division for a positive divisor (C++ division truncates toward zero).
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

std::int64_t floor_mod(std::int64_t a, std::int64_t b) { return a - floor_div(a, b) * b; }

// The sequence is trusted across at most an hour of pulses: beyond that a board restart that
// happens to continue near the old number is likelier than an hour-long CAN outage.
constexpr std::int64_t kMaxBridgeSeconds = 3600;

}  // namespace

TstUs tst_from_us_since_pps(const PpsAnchor& anchor, std::uint32_t us_since_pps, HostNs event_host_ns) {
  // Round the host gap to the nearest µs: half a µs is far below anything the result depends on.
  const std::int64_t elapsed_us = floor_div(event_host_ns - anchor.host_ns + 500, 1000);
  const TstUs estimate_us = anchor.tst_us() + elapsed_us;
  const std::int64_t from_grid_us = estimate_us - static_cast<TstUs>(us_since_pps) - anchor.second_tst_us;
  const std::int64_t seconds = floor_div(from_grid_us + kUsPerSecond / 2, kUsPerSecond);
  return anchor.second_tst_us + seconds * kUsPerSecond + us_since_pps;
}

PpsOffsetResolver::PpsOffsetResolver(int imu_pulse_hz)
    : pulse_period_us_(kUsPerSecond / (imu_pulse_hz > 0 ? imu_pulse_hz : 100)) {}

void PpsOffsetResolver::on_pps(const PpsEvent& pps, HostNs host_ns) {
  ++stats_.pps_frames;
  if (have_pps_) {
    const TstUs step_us = pps.tst_us - last_pps_tst_us_;
    if (step_us <= 0 || step_us % kUsPerSecond != 0) ++stats_.pps_not_on_grid;
  }
  have_pps_ = true;
  last_pps_tst_us_ = pps.tst_us;
  anchor_ = PpsAnchor{pps.tst_us, 0, host_ns};
  have_anchor_ = true;
}

std::optional<TstUs> PpsOffsetResolver::on_imu_pulse(const ImuPulseEvent& pulse, HostNs host_ns) {
  ++stats_.pulses;
  if (!have_anchor_) {
    ++stats_.pulses_undated;
    return std::nullopt;
  }
  const TstUs by_host_us = tst_from_us_since_pps(anchor_, pulse.us_since_pps, host_ns);
  TstUs tst_us = by_host_us;
  bool by_sequence = false;
  if (have_pulse_) {
    const std::uint32_t step = pulse.sequence - last_pulse_sequence_;  // wraps at 2^32 like the board's
    const std::int64_t step_us = static_cast<std::int64_t>(step) * pulse_period_us_;
    if (step >= 1 && step_us <= kMaxBridgeSeconds * kUsPerSecond) {
      const TstUs by_sequence_us = last_pulse_tst_us_ + step_us;
      // The sequence and the offset must name the same instant on the PPS grid; if they do not, the
      // board restarted or the pulse train slipped, and the host clock decides.
      const bool on_grid = floor_mod(by_sequence_us - pulse.us_since_pps - anchor_.second_tst_us, kUsPerSecond) == 0;
      if (on_grid) {
        tst_us = by_sequence_us;
        by_sequence = true;
      }
    }
    if (!by_sequence) ++stats_.sequence_breaks;
  }
  if (by_sequence) {
    ++stats_.pulses_by_sequence;
  } else {
    ++stats_.pulses_by_host_time;
  }
  const TstUs second_tst_us = tst_us - pulse.us_since_pps;
  if (second_tst_us > anchor_.second_tst_us) {
    stats_.seconds_bridged += static_cast<std::uint64_t>((second_tst_us - anchor_.second_tst_us) / kUsPerSecond);
  }
  anchor_ = PpsAnchor{second_tst_us, pulse.us_since_pps, host_ns};
  have_pulse_ = true;
  last_pulse_sequence_ = pulse.sequence;
  last_pulse_tst_us_ = tst_us;
  return tst_us;
}

std::optional<TstUs> PpsOffsetResolver::resolve(std::uint32_t us_since_pps, HostNs host_ns) const {
  if (!have_anchor_) return std::nullopt;
  return tst_from_us_since_pps(anchor_, us_since_pps, host_ns);
}

}  // namespace armap::timeserver
