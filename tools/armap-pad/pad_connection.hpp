// The options every armap-pad subcommand shares: which DDS domain, interface and rig, and the
// DDS Security folder (the pad's, or a viewer's) when the rig's domain is secure.
#pragma once

#include <cstdint>
#include <optional>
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
    const std::optional<daemon::dds::SecurityFiles> files =
        security.empty() ? std::nullopt : std::optional(daemon::dds::SecurityFiles::in_folder(security));
    return daemon::dds::PadClient(domain, interface, rig_name, {files ? &*files : nullptr, commands});
  }
};

}  // namespace armap::tools::pad
