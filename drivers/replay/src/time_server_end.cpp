#include "armap/replay/time_server_end.hpp"

#include "armap/timeserver/socketcan_transport.hpp"
#include "armap/timeserver/unix_can_transport.hpp"

namespace armap::replay {

std::unique_ptr<timeserver::CanTransport> open_time_server_end(const config::RigConfig& rig) {
  const config::TimeServerConfig& ts = rig.time_server;
  if (ts.transport == config::CanTransportKind::kUnix) {
    timeserver::UnixCanOptions o;
    o.local_address = ts.unix_peer_address;
    o.peer_address = ts.unix_address;
    o.interface_name = ts.can_interface;
    return std::make_unique<timeserver::UnixCanTransport>(o);
  }
  timeserver::SocketCanOptions o;
  o.interface = ts.can_interface;
  o.ids = ts.ids;
  return std::make_unique<timeserver::SocketCanTransport>(o);
}

}  // namespace armap::replay
