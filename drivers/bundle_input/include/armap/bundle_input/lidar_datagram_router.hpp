// Lidar datagrams to the rig's RS-16 decoders: the one routing step between a net::PacketSource
// (UdpSource on the rig's sockets, PcapSource on a recording) and an Rs16Stream per lidar, for
// BundleSensorReader, PcapScanReader, armap-decode, armap-features and the daemon alike.
//
// The source has already said which lidar and which stream a datagram belongs to: its binding
// (Datagram::binding, an index into the source's bindings, each naming a rig lidar and MSOP or
// DIFOP). A live source has one socket per binding; a recording is matched to the bindings by
// destination port, and by sender address too when it is a bundle (lidar_pcap_options).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/net/datagram.hpp"
#include "armap/net/pcap_source.hpp"
#include "armap/net/udp_binding.hpp"
#include "armap/robosense/rs16_stream.hpp"

namespace armap::bundle_input {

// How a recording's datagrams are matched to the rig's lidars.
enum class LidarMatch : std::uint8_t {
  kSenderAndPort,  // a bundle's lidar.pcap: sent from the lidar's lidar_ip to one of its ports
  kPortOnly,       // a capture from elsewhere (tcpdump, a replay from another host): ports only
};

// PcapSource options for the rig's lidars (every lidar, or only rig.lidars[lidar] when lidar >= 0),
// throwing the reader's io::IoError at a corrupt record.
net::PcapSourceOptions lidar_pcap_options(const config::RigConfig& rig, LidarMatch match, int lidar = -1);

struct RoutedDatagram {
  int lidar = -1;  // rig index of the stream it went to; -1: no lidar's binding, not decoded
  net::PortRole role = net::PortRole::kMsop;
  robosense::MsopCheck msop;    // role kMsop: the decoder's verdict
  robosense::DifopCheck difop;  // role kDifop
};

class LidarDatagramRouter {
 public:
  // One Rs16Stream per rig lidar that a binding names; its scans carry the rig index as lidar_id.
  // `bindings` are the source's (UdpSource::bindings(), PcapSource::bindings()).
  LidarDatagramRouter(const config::RigConfig& rig, std::span<const net::UdpBinding> bindings,
                      const robosense::Rs16StreamOptions& options = {});

  RoutedDatagram route(const net::Datagram& d);
  // End of input: every stream closes its open scan.
  void finish();

  bool has_stream(std::size_t lidar) const { return lidar < streams_.size() && streams_[lidar] != nullptr; }
  robosense::Rs16Stream& stream(std::size_t lidar) { return *streams_.at(lidar); }
  const robosense::Rs16Stream& stream(std::size_t lidar) const { return *streams_.at(lidar); }
  // Datagrams without a lidar binding (kNoBinding, or a binding of no lidar).
  std::uint64_t unrouted() const { return unrouted_; }

 private:
  struct Route {
    int lidar = -1;
    net::PortRole role = net::PortRole::kMsop;
  };
  std::vector<std::unique_ptr<robosense::Rs16Stream>> streams_;  // by rig index, null if unbound
  std::vector<Route> routes_;                                    // by binding index
  std::uint64_t unrouted_ = 0;
};

}  // namespace armap::bundle_input
