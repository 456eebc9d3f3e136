// The time server's end of the daemon's CAN transport, from the rig the daemon runs with:
//   transport unix:      a UnixCanTransport bound at time_server.unix_peer_address, sending to the
//                        daemon's time_server.unix_address;
//   transport socketcan: a SocketCanTransport on time_server.can_interface (a vcan on a desk),
//                        receiving the rig's ids (HOST_CAM_TRIGGER among them).
#pragma once

#include <memory>

#include "armap/config/rig_config.hpp"
#include "armap/timeserver/can_transport.hpp"

namespace armap::replay {

// Throws std::system_error naming the address or interface (EAFNOSUPPORT: no CAN in this kernel).
std::unique_ptr<timeserver::CanTransport> open_time_server_end(const config::RigConfig& rig);

}  // namespace armap::replay
