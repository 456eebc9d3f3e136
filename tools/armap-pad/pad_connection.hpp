// The options every armap-pad subcommand shares: which DDS domain, interface and rig.
#pragma once

#include <cstdint>
#include <string>

namespace armap::tools::pad {

struct PadConnection {
  std::uint32_t domain = 0;
  std::string interface;  // empty: Cyclone's choice
  std::string rig_name;   // empty: the one daemon there is
};

}  // namespace armap::tools::pad
