// What dds_fake_daemon pretends to be: a rig walking a circle, recording when told to, capturing
// only while recording, with the guidance flags it is told to raise. Pure (no DDS, no clock of
// its own): the caller passes the time and publishes what it fills.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "armap.h"
#include "armap/daemon/dds/command.hpp"

namespace armap::test {

class FakeRig {
 public:
  // flags: the guidance flags that hold throughout, since start_host_ns.
  FakeRig(std::vector<armap_msg_GuidanceFlag> flags, std::int64_t start_host_ns)
      : flags_(std::move(flags)), since_host_ns_(start_host_ns) {}

  // Acts on a request and says what it did; `log` gets one line per action taken ("acted ...")
  // or refused ("refused ..."), which the tests count.
  daemon::dds::CommandResultData handle(const daemon::dds::CommandRequest& request, double t_s, std::string& log);

  // Fill the messages for time t_s (seconds since start); the messages come with rig_name set.
  void fill_state(armap_msg_DaemonState& state, std::uint64_t seq, std::int64_t host_ns, double t_s) const;
  void fill_pose(armap_msg_PoseSample& pose, std::uint64_t sweep, double t_s) const;
  void fill_preview(armap_msg_MapPreview& preview, std::uint64_t seq, double t_s) const;

  bool recording() const { return recording_; }

 private:
  std::vector<armap_msg_GuidanceFlag> flags_;
  bool recording_ = false;
  double recording_since_s_ = 0.0;
  std::string bundle_path_;
  std::uint32_t sessions_ = 0;
  std::uint32_t captures_ = 0;
  std::int64_t since_host_ns_ = 0;
};

}  // namespace armap::test
