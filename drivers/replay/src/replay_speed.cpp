#include "armap/replay/replay_speed.hpp"

#include <cstdio>

namespace armap::replay {

std::string to_string(const ReplaySpeed& speed) {
  if (speed.max) return "max";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%gx", speed.factor);
  return buf;
}

}  // namespace armap::replay
