#include "armap/daemon/lidar_receive_stage.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "armap/net/net_error.hpp"

namespace armap::daemon {
namespace {

net::UdpSourceOptions source_options(const config::RigConfig& rig, NoticeRing& notices) {
  net::UdpSourceOptions o;
  o.receive_buffer_bytes = rig.daemon.udp_receive_buffer_bytes;
  // Setup happens before the threads start; the supervisor logs these with the rest.
  o.warn = [&notices](std::string_view text) {
    notices.post(NoticeLevel::kWarning, "%.*s", static_cast<int>(text.size()), text.data());
  };
  return o;
}

}  // namespace

void refuse_if_lidar_ports_taken(const config::RigConfig& rig) {
  for (const net::UdpBinding& b : net::lidar_bindings(rig)) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) throw net::NetError(std::string("socket: ") + std::strerror(errno));
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(b.port);
    std::memcpy(&addr.sin_addr, b.local_ip.data(), 4);
    // No SO_REUSEADDR here: the bind fails if any socket holds the port, ours or another's.
    const int rc = ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
    const int err = errno;
    ::close(fd);
    if (rc != 0 && err == EADDRINUSE) {
      throw net::NetError(b.label + ": UDP port " + std::to_string(b.port) + " on " + io::format_ipv4(b.local_ip) +
                          " is in use by another process (is another armapd running? `ss -ulpn sport = :" +
                          std::to_string(b.port) + "` names it)");
    }
  }
}

LidarReceiveStage::LidarReceiveStage(const config::RigConfig& rig, DaemonRings& rings, DaemonHealth& health,
                                     const std::atomic<bool>& recording)
    : batch_(64, LidarDatagramItem::kCapacity), rings_(rings), health_(health), recording_(recording) {
  for (const config::LidarConfig& lidar : rig.lidars) {
    io::Ipv4Address ip{};
    io::parse_ipv4(lidar.lidar_ip, ip);
    lidar_ip_.push_back(ip);
  }
  source_ = std::make_unique<net::UdpSource>(net::lidar_bindings(rig), source_options(rig, rings.receive_notices));
  last_kernel_drops_.assign(source_->bindings().size(), 0);
}

void LidarReceiveStage::handle(const net::Datagram& d) {
  const net::UdpBinding& b = source_->bindings()[d.binding];
  const auto lidar = static_cast<std::size_t>(b.lidar_index);
  // The rig names each lidar's address: a datagram from elsewhere on its port is not that lidar's
  // (a second unit on the wrong IP, a stray sender) and is counted, not decoded or recorded.
  if (b.lidar_index < 0 || lidar >= lidar_ip_.size() || d.src.ip != lidar_ip_[lidar]) {
    bump(health_.receive.unknown_sender);
    std::uint32_t ip = 0;
    std::memcpy(&ip, d.src.ip.data(), 4);
    health_.receive.last_unknown_ip.store(ip, std::memory_order_relaxed);
    return;
  }
  LidarReceiveHealth& h = health_.receive.lidars[lidar];
  bump(h.datagrams);
  bump(h.bytes, d.size);
  if (d.truncated()) bump(h.truncated);
  h.last_host_ns.store(static_cast<std::uint64_t>(d.host_ns), std::memory_order_relaxed);
  const auto fill = [&](LidarDatagramItem& item) {
    item.host_ns = d.host_ns;
    item.src = d.src;
    item.dst = d.dst;
    item.binding = d.binding;
    item.size = static_cast<std::uint16_t>(d.size);
    std::memcpy(item.bytes.data(), d.payload().data(), d.size);
  };
  if (!rings_.lidar_to_pipeline.try_emplace_with(fill)) bump(h.pipeline_drops);
  if (recording_.load(std::memory_order_relaxed) && !rings_.lidar_to_recorder.try_emplace_with(fill)) {
    bump(h.recorder_drops);
  }
}

void LidarReceiveStage::run(const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    bump(health_.receive.heartbeat);
    // 50 ms: the stop flag and the heartbeat are seen promptly while the lidars are silent.
    if (!source_->wait_readable(50)) continue;
    batch_.clear();
    while (source_->next(batch_) > 0) {
      for (const net::Datagram& d : batch_) handle(d);
      batch_.clear();
    }
    for (std::size_t i = 0; i < last_kernel_drops_.size(); ++i) {
      const std::uint64_t drops = source_->stats(i).kernel_drops;
      if (drops == last_kernel_drops_[i]) continue;
      const int lidar = source_->bindings()[i].lidar_index;
      if (lidar >= 0) bump(health_.receive.lidars[static_cast<std::size_t>(lidar)].kernel_drops, drops - last_kernel_drops_[i]);
      last_kernel_drops_[i] = drops;
    }
  }
}

}  // namespace armap::daemon
