#include "armap/replay/local_addresses.hpp"

#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <system_error>

namespace armap::replay {

namespace {

io::Ipv4Address parse_or_throw(const std::string& text, const std::string& key) {
  io::Ipv4Address a{};
  if (!io::parse_ipv4(text, a)) throw config::RigConfigError(key + ": expected a dotted quad, got '" + text + "'");
  return a;
}

io::Ipv4Address from_sockaddr(const sockaddr* sa) {
  io::Ipv4Address a{};
  std::memcpy(a.data(), &reinterpret_cast<const sockaddr_in*>(sa)->sin_addr.s_addr, 4);
  return a;
}

const InterfaceAddress* owner(const io::Ipv4Address& a, const std::vector<InterfaceAddress>& interfaces) {
  for (const InterfaceAddress& i : interfaces) {
    if (i.up && i.address == a) return &i;
  }
  return nullptr;
}

bool loopback_holds_127(const std::vector<InterfaceAddress>& interfaces) {
  return std::any_of(interfaces.begin(), interfaces.end(),
                     [](const InterfaceAddress& i) { return i.up && i.loopback && in_loopback_net(i.address); });
}

}  // namespace

std::vector<InterfaceAddress> current_interface_addresses() {
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) throw std::system_error(errno, std::generic_category(), "getifaddrs");
  std::vector<InterfaceAddress> out;
  for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    InterfaceAddress a;
    a.interface = i->ifa_name;
    a.address = from_sockaddr(i->ifa_addr);
    if (i->ifa_netmask != nullptr) {
      const io::Ipv4Address m = from_sockaddr(i->ifa_netmask);
      a.prefix_length = std::popcount(static_cast<unsigned>(m[0])) + std::popcount(static_cast<unsigned>(m[1])) +
                        std::popcount(static_cast<unsigned>(m[2])) + std::popcount(static_cast<unsigned>(m[3]));
    }
    a.loopback = (i->ifa_flags & IFF_LOOPBACK) != 0;
    a.up = (i->ifa_flags & IFF_UP) != 0;
    out.push_back(a);
  }
  ::freeifaddrs(list);
  return out;
}

std::vector<io::Ipv4Address> replay_addresses(const config::RigConfig& rig) {
  std::vector<io::Ipv4Address> out;
  auto add = [&out](const io::Ipv4Address& a) {
    if (std::find(out.begin(), out.end(), a) == out.end()) out.push_back(a);
  };
  for (std::size_t i = 0; i < rig.lidars.size(); ++i) {
    add(parse_or_throw(rig.lidars[i].lidar_ip, "lidars[" + std::to_string(i) + "].lidar_ip"));
  }
  for (std::size_t i = 0; i < rig.lidars.size(); ++i) {
    add(parse_or_throw(rig.lidars[i].host_ip, "lidars[" + std::to_string(i) + "].host_ip"));
  }
  return out;
}

bool in_loopback_net(const io::Ipv4Address& a) { return a[0] == 127; }

bool is_local(const io::Ipv4Address& a, const std::vector<InterfaceAddress>& interfaces) {
  if (owner(a, interfaces) != nullptr) return true;
  return in_loopback_net(a) && loopback_holds_127(interfaces);
}

std::optional<std::string> destination_refusal(const io::Ipv4Address& host_ip,
                                               const std::vector<InterfaceAddress>& interfaces,
                                               bool namespace_created_by_us) {
  if (in_loopback_net(host_ip)) return std::nullopt;
  const InterfaceAddress* i = owner(host_ip, interfaces);
  if (i != nullptr && (namespace_created_by_us || i->loopback)) return std::nullopt;
  const std::string a = io::format_ipv4(host_ip);
  if (i == nullptr) {
    return "the destination " + a + " is not an address of this network namespace: replay traffic goes only to "
           "127.0.0.0/8 or into a network namespace made for the replay";
  }
  return "the destination " + a + " is an address of interface " + i->interface +
         " of this machine's own network, not of a loopback: replay traffic goes only to 127.0.0.0/8 or into a "
         "network namespace made for the replay";
}

NetworkPlan plan_network(const config::RigConfig& rig, const std::vector<InterfaceAddress>& interfaces,
                         bool may_create_namespace) {
  NetworkPlan plan;
  plan.addresses = replay_addresses(rig);
  for (const io::Ipv4Address& a : plan.addresses) {
    if (!is_local(a, interfaces)) plan.missing.push_back(a);
  }
  std::string refusal;
  if (plan.missing.empty()) {
    for (const config::LidarConfig& l : rig.lidars) {
      io::Ipv4Address host{};
      io::parse_ipv4(l.host_ip, host);
      if (const auto r = destination_refusal(host, interfaces, false)) {
        refusal = *r;
        break;
      }
    }
    if (refusal.empty()) return plan;
  } else {
    refusal = "the rig's address" + std::string(plan.missing.size() > 1 ? "es " : " ") + format_addresses(plan.missing) +
              (plan.missing.size() > 1 ? " are" : " is") + " not assigned to any interface of this network namespace";
  }
  if (may_create_namespace) {
    plan.choice = NetworkChoice::kCreateNamespace;
    plan.reason = refusal;
    return plan;
  }
  plan.choice = NetworkChoice::kRefuse;
  std::string adds;
  for (const io::Ipv4Address& a : plan.addresses) {
    if (!in_loopback_net(a)) adds += "ip addr add " + io::format_ipv4(a) + "/32 dev lo; ";
  }
  plan.reason = refusal + ". Run the daemon and armap-replay inside a network namespace that has " +
                format_addresses(plan.addresses) + " (e.g. `unshare -n sh -c 'ip link set lo up; " + adds +
                "armapd --rig RIG & armap-replay BUNDLE'`), use --with-daemon, or use --loopback-rig";
  return plan;
}

std::string format_addresses(const std::vector<io::Ipv4Address>& addresses) {
  std::string s;
  for (const io::Ipv4Address& a : addresses) s += (s.empty() ? "" : ", ") + io::format_ipv4(a);
  return s;
}

}  // namespace armap::replay
