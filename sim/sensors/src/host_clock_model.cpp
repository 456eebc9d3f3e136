// Host realtime clock vs TST and receive latencies (what the recorder's timestamps look like).
#include "armap/sim/sensors/host_clock_model.hpp"

#include <algorithm>
#include <cmath>

namespace armap::sim {

HostClockModel::HostClockModel(const HostClockConfig& config, TstUs tst_origin_us, std::uint64_t seed)
    : config_(config),
      tst_origin_us_(tst_origin_us),
      udp_rng_(seed, "host-clock-udp"),
      can_rng_(seed, "host-clock-can") {}

HostNs HostClockModel::host_at(TstUs tst_us) const {
  // host = TST(origin) + offset + elapsed * (1 + drift): the elapsed part stays in integers, only
  // the small drift correction goes through a double (exact to well under 1 ns for days).
  const std::int64_t elapsed_ns = (tst_us - tst_origin_us_) * 1000;
  const auto drift_ns =
      static_cast<std::int64_t>(std::llround(static_cast<double>(elapsed_ns) * config_.drift_ppm * 1e-6));
  return tst_origin_us_ * 1000 + seconds_to_host(config_.offset_s) + elapsed_ns + drift_ns;
}

HostNs HostClockModel::receive(TstUs tst_us, double latency_us, double jitter_us, Random& rng, HostNs& last_ns) {
  const double u = rng.uniform();
  const double jitter = -jitter_us * std::log1p(-u);  // exponential, mean jitter_us
  const HostNs t = host_at(tst_us) + static_cast<HostNs>(std::llround((latency_us + jitter) * 1000.0));
  last_ns = std::max(last_ns, t);
  return last_ns;
}

HostNs HostClockModel::udp_receive(TstUs tst_us) {
  return receive(tst_us, config_.udp_latency_us, config_.udp_jitter_us, udp_rng_, last_udp_ns_);
}

HostNs HostClockModel::can_receive(TstUs tst_us) {
  return receive(tst_us, config_.can_latency_us, config_.can_jitter_us, can_rng_, last_can_ns_);
}

}  // namespace armap::sim
