// The host clock against the time server's (TST): a line fitted to the lower envelope of the
// time-server frames' receive times, so that a host instant (a kernel receive time, the moment a
// pose left on DDS) can be put on the TST timeline and a TST instant (when a point was measured)
// on the host's.
//
// Every TS_PPS and TS_IMU_PULSE frame names a TST instant exactly (the PPS edge, the pulse) and
// reaches the host a little later: bus arbitration, the adapter, the kernel and the reading thread
// add a delay that is never negative and mostly small, with a tail (a busy bus, a descheduled
// thread). So for each frame
//     y = host_us - tst_us = offset(t) + delay,   delay >= d_min >= 0,
// and offset(t) drifts with the host crystal (tens of ppm) and steps when the host clock is set.
// Per second, the smallest y is the frame that waited least (100 pulses a second: one of them has
// met an idle bus and a running thread); a least-squares line through the last minute of those
// minima is the model, their residual spread its uncertainty. d_min itself (a CAN frame's ~0.1 ms
// on the wire) is not observable from the host: TST from the model is late by it, by design the
// same for every frame. Nothing assumes the rate is near 1: a replay at X times real time is a
// line of slope 1/X - 1, fitted the same way.
//
// A second whose minimum is off the line by more than `step_us` is an outlier (a second in which
// every frame was held up); `steps_to_reset` of them in a row are a host clock step (NTP, a
// manual date): the model starts again from them. Causal, pure, no allocation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "armap/types/time.hpp"

namespace armap::clock {

struct HostTstModelParams {
  double bucket_s = 1.0;       // one minimum per this much TST
  double step_us = 5000;       // a minimum this far off the line is not the clock's
  int steps_to_reset = 3;      // that many in a row: the host clock stepped
  // Fewer minima than this: offset only (slope 0). Two already give the rate, which matters when it
  // is far from 1: a bundle replayed at 5x runs TST five times faster than the host clock.
  int min_buckets_for_drift = 2;
};

struct HostTstModelStats {
  std::uint64_t frames = 0;
  std::uint64_t buckets = 0;   // seconds closed
  std::uint64_t outliers = 0;  // seconds whose minimum was off the line (not used)
  std::uint64_t resets = 0;    // host clock steps
  std::uint64_t rejected = 0;  // frames older than the current second, or non-monotonic TST
};

class HostTstModel {
 public:
  static constexpr std::size_t kWindow = 64;  // seconds kept: a minute of minima

  explicit HostTstModel(const HostTstModelParams& params = {});

  // A frame that names `tst_us` exactly and was received at `host_ns`.
  void add(HostNs host_ns, TstUs tst_us);

  bool valid() const { return count_ > 0; }
  // Valid, fitted on two seconds or more, and the newest second agreed with it: fit to stamp with.
  bool settled() const { return count_ >= 2 && pending_count_ == 0; }
  // The TST of a host instant, and the host instant of a TST (0 when !valid()).
  TstUs to_tst(HostNs host_ns) const;
  HostNs to_host(TstUs tst_us) const;

  double drift_ppm() const { return slope_ * 1e6; }   // host gains this much per TST second
  double offset_us() const { return intercept_us_; }  // host - TST at the newest minimum (incl. d_min)
  double residual_rms_us() const { return residual_rms_us_; }  // of the minima about the line
  double span_s() const;                              // TST the kept minima cover
  const HostTstModelStats& stats() const { return stats_; }

 private:
  struct Minimum {
    double t_s = 0;   // TST seconds relative to t0_us_
    double y_us = 0;  // host_us - tst_us of the frame that waited least in its second
    // Chosen against a line with a rate: the least-delayed frame. Before the rate is known the
    // second's lowest y is chosen, which at a rate far from 1 is its last frame, whatever it waited.
    bool detrended = false;
  };
  void close_bucket();
  void fit();
  void reset_to_bucket();
  double predict_us(double t_s) const { return intercept_us_ + slope_ * (t_s - anchor_t_s_) * 1e6; }

  HostTstModelParams params_;
  std::array<Minimum, kWindow> minima_{};
  std::size_t head_ = 0, count_ = 0;  // ring of the kept minima, oldest at head_
  TstUs t0_us_ = 0;                   // origin of t_s (the first frame)
  bool have_origin_ = false;
  // The open second.
  std::int64_t bucket_index_ = -1;
  Minimum bucket_min_;
  double bucket_key_ = 0;  // bucket_min_'s y against the line
  bool bucket_open_ = false;
  // Outliers in a row (kept, to restart from them if they are a step).
  std::array<Minimum, 8> pending_{};
  int pending_count_ = 0;
  // The line: y = intercept + slope * (t - anchor_t), anchored at the newest minimum.
  double anchor_t_s_ = 0;
  double intercept_us_ = 0;
  double slope_ = 0;
  double residual_rms_us_ = 0;
  HostTstModelStats stats_;
};

}  // namespace armap::clock
