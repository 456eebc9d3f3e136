// A private network namespace for the replayer and the daemon it starts (--with-daemon), so the
// rig's real addresses (192.168.1.x) can exist on a loopback that nothing else on the machine
// sees: unshare(CLONE_NEWNET), then lo up and each address on lo as a /32.
//
// Through rtnetlink rather than by running `ip`: no dependency on iproute2 being installed and on
// PATH, and a failure comes back as the errno of the one request that failed, with the address it
// was for.
//
// unshare() moves only the calling thread: call it before any other thread exists (the emulator's,
// the daemon's fork); everything started afterwards lives in the new namespace.
#pragma once

#include <string>

#include "armap/io/udp_frame.hpp"

namespace armap::replay {

// 0 once the calling thread is in a new network namespace with lo up; else the errno (EPERM: not
// allowed here, e.g. without CAP_SYS_ADMIN) and nothing changed.
int enter_private_network_namespace();

// Brings an interface up (RTM_NEWLINK). Throws std::system_error naming it.
void set_interface_up(const std::string& interface);

// Adds a.b.c.d/32 to the interface (RTM_NEWADDR); an address already there is fine. Throws
// std::system_error naming the address.
void add_interface_address(const std::string& interface, const io::Ipv4Address& address);

}  // namespace armap::replay
