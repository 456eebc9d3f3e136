// A DDS domain participant, optionally pinned to one network interface.
//
// Without an interface Cyclone picks the "best" one itself (the wired NIC on the rig, whatever
// CYCLONEDDS_URI says otherwise), which on a shared machine means test traffic on the office
// LAN. With one, the domain is created from cyclone_config(): only that interface, and for the
// loopback ("lo") no multicast and 127.0.0.1 as the discovery peer, the configuration
// architecture.md §3 ran on this machine. A process can configure a domain id only once
// (dds_create_domain refuses a second time), so one process opens one pinned Participant per
// domain and shares it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "armap/daemon/dds/entity.hpp"
#include "armap/daemon/dds/security.hpp"

namespace armap::daemon::dds {

// DDSI maps a domain id to UDP ports: 7400 + 250 * id must stay below 65536, and Cyclone
// accepts 0..230.
inline constexpr std::uint32_t kMaxDomainId = 230;

// True for a Linux interface name (1..15 of letters, digits, '_', '-', '.', ':'); anything else
// is refused before it reaches the XML.
bool valid_interface_name(std::string_view name);

// The Cyclone XML configuration that pins a domain to `interface` (valid_interface_name, else
// std::invalid_argument); trace_discovery: with discovery's trace on (for SecurityMonitor).
std::string cyclone_config(std::string_view interface, bool trace_discovery = false);

class Participant {
 public:
  // domain_id: 0..kMaxDomainId; interface: empty = Cyclone's default (CYCLONEDDS_URI or its own
  // choice), else the one interface to use. Throws std::invalid_argument for a bad id or name,
  // DdsError when Cyclone refuses.
  // security: DDS Security's files for this participant (security.hpp), handed to Cyclone as they
  // are (PadClient and DdsBridge check them first, for a message that names the file; the tests'
  // intruders do not); none: no security.
  explicit Participant(std::uint32_t domain_id, const std::string& interface = "",
                       const std::optional<SecurityFiles>& security = std::nullopt);

  dds_entity_t handle() const { return participant_.handle(); }
  std::uint32_t domain_id() const { return domain_id_; }
  const std::string& interface() const { return interface_; }

 private:
  std::uint32_t domain_id_;
  std::string interface_;
  Entity domain_;  // only when pinned; declared first so the participant goes before it
  Entity participant_;
};

}  // namespace armap::daemon::dds
