#include "armap/daemon/dds/participant.hpp"

#include <memory>
#include <stdexcept>

#include "armap/daemon/dds/dds_error.hpp"

namespace armap::daemon::dds {

bool valid_interface_name(std::string_view name) {
  if (name.empty() || name.size() > 15) return false;  // IFNAMSIZ - 1
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.' || c == ':';
    if (!ok) return false;
  }
  return true;
}

std::string cyclone_config(std::string_view interface, bool trace_discovery) {
  if (!valid_interface_name(interface)) {
    throw std::invalid_argument("not a network interface name: '" + std::string(interface) + "'");
  }
  std::string general = "<General><Interfaces><NetworkInterface name=\"" + std::string(interface) +
                        "\"/></Interfaces>";
  std::string discovery;
  if (interface == "lo") {
    // The loopback is not multicast-capable unless someone switched it on; say so rather than
    // depend on it, and find the other processes of this host by unicast. Unicast discovery probes
    // the ports of participant indexes 0..MaxAutoParticipantIndex: 20 processes per domain.
    general += "<AllowMulticast>false</AllowMulticast>";
    discovery =
        "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
        "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>";
  }
  general += "</General>";
  // Discovery's trace, for the security monitor's sink (security_monitor.hpp): where Cyclone says
  // which remote participants and endpoints security did not allow.
  if (trace_discovery) general += "<Tracing><Category>discovery</Category></Tracing>";
  return "<CycloneDDS><Domain id=\"any\">" + general + discovery + "</Domain></CycloneDDS>";
}

Participant::Participant(std::uint32_t domain_id, const std::string& interface,
                         const std::optional<SecurityFiles>& security)
    : domain_id_(domain_id), interface_(interface) {
  if (domain_id > kMaxDomainId) {
    throw std::invalid_argument("DDS domain id " + std::to_string(domain_id) + " is above " +
                                std::to_string(kMaxDomainId));
  }
  if (!interface.empty()) {
    const std::string config = cyclone_config(interface, security.has_value());
    const dds_entity_t domain = dds_create_domain(domain_id, config.c_str());
    if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
      throw DdsError("dds_create_domain",
                     "domain " + std::to_string(domain_id) + " on " + interface +
                         ": this process already has that domain; share its Participant",
                     domain);
    }
    domain_ = Entity(check(domain, "dds_create_domain", "domain " + std::to_string(domain_id) + " on " + interface));
  }
  if (!security) {
    participant_ = Entity(check(dds_create_participant(domain_id, nullptr, nullptr), "dds_create_participant",
                                "domain " + std::to_string(domain_id)));
    return;
  }
  const std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)> qos(dds_create_qos(), &dds_delete_qos);
  set_security_qos(qos.get(), *security);
  participant_ = Entity(check(dds_create_participant(domain_id, qos.get(), nullptr), "dds_create_participant",
                              "domain " + std::to_string(domain_id) + " with DDS Security (" + security->certificate +
                                  ")"));
}

}  // namespace armap::daemon::dds
