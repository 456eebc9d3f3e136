// Where the replay's traffic may go, decided before any socket is opened.
//
// The datagrams must come from the rig's lidar addresses, so every lidar_ip (the sockets bind them)
// and every host_ip (the daemon binds them) has to be an address of this network namespace. And
// the replay must never spray the machine's own network with a recording: a destination is
// allowed only when it is
//   - in 127.0.0.0/8, or
//   - inside a network namespace the replayer created itself, or
//   - an address of a loopback interface: how a namespace made for the replay looks
//     (`unshare -n` + `ip addr add 192.168.1.102/32 dev lo`); traffic to it never leaves the host.
// A host_ip that is the address of a real interface (the backpack's own eth0) is refused.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/io/udp_frame.hpp"

namespace armap::replay {

struct InterfaceAddress {
  std::string interface;  // "lo", "eth0"
  io::Ipv4Address address{};
  int prefix_length = 32;
  bool loopback = false;  // IFF_LOOPBACK
  bool up = false;        // IFF_UP
};

// The IPv4 addresses of this network namespace (getifaddrs). Throws std::system_error.
std::vector<InterfaceAddress> current_interface_addresses();

// Every lidar_ip and host_ip of the rig, each once, in rig order. Throws config::RigConfigError
// for an address that is not a dotted quad.
std::vector<io::Ipv4Address> replay_addresses(const config::RigConfig& rig);

bool in_loopback_net(const io::Ipv4Address& a);  // 127.0.0.0/8

// Assigned to an interface that is up; anything in 127.0.0.0/8 counts while an up loopback
// interface holds an address there (the kernel routes the whole /8 to it).
bool is_local(const io::Ipv4Address& a, const std::vector<InterfaceAddress>& interfaces);

// The rule above for one destination; nullopt when allowed, else the sentence that refuses it.
std::optional<std::string> destination_refusal(const io::Ipv4Address& host_ip,
                                               const std::vector<InterfaceAddress>& interfaces,
                                               bool namespace_created_by_us);

enum class NetworkChoice {
  kCurrent,          // every address is here and every destination allowed: play in this namespace
  kCreateNamespace,  // --with-daemon: make a private namespace and put the addresses on its lo
  kRefuse,           // into a running daemon: the user must provide the namespace (or --loopback-rig)
};

struct NetworkPlan {
  NetworkChoice choice = NetworkChoice::kCurrent;
  std::vector<io::Ipv4Address> addresses;  // replay_addresses(rig)
  std::vector<io::Ipv4Address> missing;    // not assigned here
  std::string reason;                      // why not kCurrent: the refusal, or why a namespace is made
};

// may_create_namespace: --with-daemon (the replayer starts the daemon, so both can live in a
// namespace it makes); otherwise the daemon already runs where it runs.
NetworkPlan plan_network(const config::RigConfig& rig, const std::vector<InterfaceAddress>& interfaces,
                         bool may_create_namespace);

// "192.168.1.200, 192.168.1.201, 192.168.1.102"
std::string format_addresses(const std::vector<io::Ipv4Address>& addresses);

}  // namespace armap::replay
