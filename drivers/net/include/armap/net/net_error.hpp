// The exception of drivers/net's setup paths (opening, binding, configuring sockets and files).
// Receiving never throws: per-socket problems are counted in UdpSource::stats().
#pragma once

#include <stdexcept>
#include <string>

namespace armap::net {

class NetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace armap::net
