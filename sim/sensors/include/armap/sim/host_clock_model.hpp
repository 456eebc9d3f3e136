// The host computer's realtime clock against TST (offset and drift) and the receive latencies of
// each link, which turn wire times into the host timestamps a recorder writes.
#pragma once

#include <cstdint>

#include "armap/core/time.hpp"
#include "armap/sim/random.hpp"

namespace armap::sim {

struct HostClockConfig {
  double offset_s = 0.35;       // host realtime - TST at t = 0
  double drift_ppm = 12.0;      // host clock rate error
  // Receive latencies: a fixed part plus an exponential tail (kernel, NIC, USB, CAN controller).
  double udp_latency_us = 80.0, udp_jitter_us = 40.0;
  double can_latency_us = 300.0, can_jitter_us = 150.0;
};

class HostClockModel {
 public:
  HostClockModel(const HostClockConfig& config, TstUs tst_origin_us, std::uint64_t seed);
  // Host realtime (ns) that corresponds to the TST instant, without latency.
  HostNs host_at(TstUs tst_us) const;
  // Host receive time of a datagram / CAN frame that was on the wire at tst_us.
  HostNs udp_receive(TstUs tst_us);
  HostNs can_receive(TstUs tst_us);

 private:
  HostClockConfig config_;
  TstUs tst_origin_us_;
  Random udp_rng_, can_rng_;
};

}  // namespace armap::sim
