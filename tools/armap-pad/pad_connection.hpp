// The options every armap-pad subcommand shares: which DDS domain, interface and rig, and the
// DDS Security folder (the pad's, or a viewer's) when the rig's domain is secure.
#pragma once

#include <cstdint>
#include <string>

#include "armap/daemon/dds/pad_client.hpp"

namespace armap::tools::pad {

struct PadConnection {
  std::uint32_t domain = 0;
  std::string interface;  // empty: Cyclone's choice
  std::string rig_name;   // empty: the one daemon there is
  std::string security;   // folder of scripts/dds-security/make-certs.sh; empty: no security

  // The client for a subcommand: `commands` false for those that only read (state, watch).
  daemon::dds::PadClient client(bool commands) const {
    return daemon::dds::PadClient(domain, interface, rig_name, {daemon::dds::security_files_in(security), commands});
  }
};

}  // namespace armap::tools::pad
