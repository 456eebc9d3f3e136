// The host computer's realtime clock against TST (offset and drift) and the receive latencies of
// each link, which turn wire times into the host timestamps a recorder writes.
#pragma once

#include <climits>
#include <cstdint>

#include "armap/types/time.hpp"
#include "armap/sim/common/random.hpp"

namespace armap::sim {

struct HostClockConfig {
  double offset_s = 0.35;   // host realtime - TST at t = 0
  double drift_ppm = 12.0;  // host clock rate error
  // Receive latencies: a fixed part plus an exponential tail (kernel, NIC, USB, CAN controller).
  double udp_latency_us = 80.0, udp_jitter_us = 40.0;
  double can_latency_us = 300.0, can_jitter_us = 150.0;
};

class HostClockModel {
 public:
  HostClockModel(const HostClockConfig& config, TstUs tst_origin_us, std::uint64_t seed);
  // Host realtime (ns) that corresponds to the TST instant, without latency.
  HostNs host_at(TstUs tst_us) const;
  // Host receive time of a datagram / CAN frame that was on the wire at tst_us: host_at(tst_us)
  // + fixed latency + exponential jitter (mean *_jitter_us). Call in wire order per link (all
  // datagrams of both lidars sorted by sent_tst_us, they share one NIC; CAN frames in bus order):
  // a NIC or CAN controller hands frames over in the order they arrived, so a receive time is
  // never earlier than the previous one on the same link; a sample whose jitter would put it
  // before its predecessor is delivered right after it instead (same nanosecond).
  HostNs udp_receive(TstUs tst_us);
  HostNs can_receive(TstUs tst_us);

 private:
  HostNs receive(TstUs tst_us, double latency_us, double jitter_us, Random& rng, HostNs& last_ns);

  HostClockConfig config_;
  TstUs tst_origin_us_;
  Random udp_rng_, can_rng_;
  HostNs last_udp_ns_ = INT64_MIN, last_can_ns_ = INT64_MIN;
};

}  // namespace armap::sim
