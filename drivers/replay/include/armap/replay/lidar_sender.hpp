// The lidars' side of the replay: one UDP socket per route (lidar x MSOP/DIFOP), bound to the
// lidar's own address and port, so the daemon receives each datagram from exactly the sender and
// port the RS-16 uses (its sockets and the recorder see nothing that tells them apart).
//
// SO_REUSEADDR, because a daemon bound to INADDR_ANY on the same port (a desk rig) must not stop
// the lidar's socket from binding; datagrams to the daemon's address still reach only the daemon
// (the kernel delivers to the most specific binding, and ours is the lidar's address).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "armap/replay/lidar_routes.hpp"

namespace armap::replay {

struct LidarSocketStats {
  std::uint64_t datagrams = 0;
  std::uint64_t bytes = 0;  // UDP payload bytes
};

class LidarSender {
 public:
  // Binds every route's source. Throws std::system_error naming the route and the address (an
  // address not assigned here gives EADDRNOTAVAIL).
  explicit LidarSender(const LidarRoutes& routes);
  ~LidarSender();
  LidarSender(const LidarSender&) = delete;
  LidarSender& operator=(const LidarSender&) = delete;

  // One datagram out of socket `route`; 0 on success, else the errno of sendto.
  int send(std::size_t route, std::span<const std::uint8_t> payload);

  const std::vector<LidarSocketStats>& stats() const { return stats_; }

 private:
  std::vector<LidarSocketRoute> routes_;
  std::vector<int> fds_;
  std::vector<std::vector<std::uint8_t>> to_;  // the encoded sockaddr_in per route, built once
  std::vector<LidarSocketStats> stats_;
};

}  // namespace armap::replay
