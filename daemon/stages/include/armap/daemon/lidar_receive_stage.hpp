// The receive thread: both lidars' UDP sockets (net::UdpSource: one socket per rig port, recvmmsg,
// kernel receive stamps) in one poll loop, each datagram copied once into a slot of the pipeline's
// ring and once into the recorder's. It never blocks on a consumer: a full ring is a counted drop.
//
// One thread for both lidars, measured against one thread each (docs/daemon.md): at ~1500
// datagrams/s a recvmmsg batch costs microseconds, so a second thread only adds a context switch.
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/daemon/daemon_health.hpp"
#include "armap/daemon/daemon_rings.hpp"
#include "armap/net/datagram.hpp"
#include "armap/net/udp_source.hpp"

namespace armap::daemon {

class LidarReceiveStage {
 public:
  // Binds the rig's ports (throws net::NetError naming the binding). `recording` is read per
  // datagram: while no session records, nothing goes to the recorder's ring.
  LidarReceiveStage(const config::RigConfig& rig, DaemonRings& rings, DaemonHealth& health,
                    const std::atomic<bool>& recording);

  // The thread's body: until `stop`.
  void run(const std::atomic<bool>& stop);

  const std::vector<net::UdpBinding>& bindings() const { return source_->bindings(); }
  // Setup warnings (receive buffer capped by rmem_max, ...), for the log.
  const std::vector<std::string>& warnings() const { return source_->warnings(); }

 private:
  void handle(const net::Datagram& d);

  std::vector<io::Ipv4Address> lidar_ip_;  // by lidar index
  std::unique_ptr<net::UdpSource> source_;
  net::DatagramBatch batch_;
  DaemonRings& rings_;
  DaemonHealth& health_;
  const std::atomic<bool>& recording_;
  std::vector<std::uint64_t> last_kernel_drops_;  // per socket
};

// Refuses, with a message naming the port, when another process holds one of the rig's lidar
// ports: UdpSource sets SO_REUSEADDR, so a second daemon would otherwise bind beside the first
// and silently share (or steal) its datagrams.
void refuse_if_lidar_ports_taken(const config::RigConfig& rig);

}  // namespace armap::daemon
