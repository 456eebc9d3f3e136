#include "armap/bundle_input/lidar_datagram_router.hpp"

#include <stdexcept>
#include <string>

namespace armap::bundle_input {

net::PcapSourceOptions lidar_pcap_options(const config::RigConfig& rig, LidarMatch match, int lidar) {
  net::PcapSourceOptions o;
  // Any destination address: a bundle is matched as the recorder received it (the rig's host_ip
  // is where the lidar sends, but a replayed capture may have been rewritten).
  for (net::UdpBinding& b : net::lidar_bindings(rig, net::BindAddress::kAny)) {
    if (lidar < 0 || b.lidar_index == lidar) o.bindings.push_back(std::move(b));
  }
  o.match_source_ip = match == LidarMatch::kSenderAndPort;
  o.rethrow_errors = true;
  return o;
}

LidarDatagramRouter::LidarDatagramRouter(const config::RigConfig& rig, std::span<const net::UdpBinding> bindings,
                                         const robosense::Rs16StreamOptions& options)
    : streams_(rig.lidars.size()) {
  routes_.reserve(bindings.size());
  for (const net::UdpBinding& b : bindings) {
    Route r;
    if (b.lidar_index >= 0) {
      const auto i = static_cast<std::size_t>(b.lidar_index);
      if (i >= rig.lidars.size()) {
        throw std::invalid_argument("LidarDatagramRouter: binding " + b.label + " names lidar " +
                                    std::to_string(b.lidar_index) + ", the rig " + rig.source_name + " has " +
                                    std::to_string(rig.lidars.size()));
      }
      if (!streams_[i]) {
        streams_[i] = std::make_unique<robosense::Rs16Stream>(rig.lidars[i], static_cast<std::uint8_t>(i), options);
      }
      r = {b.lidar_index, b.role};
    }
    routes_.push_back(r);
  }
}

RoutedDatagram LidarDatagramRouter::route(const net::Datagram& d) {
  RoutedDatagram out;
  if (d.binding >= routes_.size() || routes_[d.binding].lidar < 0) {
    ++unrouted_;
    return out;
  }
  const Route& r = routes_[d.binding];
  out.lidar = r.lidar;
  out.role = r.role;
  robosense::Rs16Stream& s = *streams_[static_cast<std::size_t>(r.lidar)];
  if (r.role == net::PortRole::kDifop) {
    out.difop = s.on_difop(d.payload());
  } else {
    out.msop = s.on_msop(d.payload());
  }
  return out;
}

void LidarDatagramRouter::finish() {
  for (auto& s : streams_) {
    if (s) s->finish();
  }
}

}  // namespace armap::bundle_input
