// After a --with-daemon run: is everything the replayer sent in the bundle the daemon recorded?
// Per stream, in order, item by item (an item the daemon recorded that was never sent is counted
// as extra, not as a failure; an item sent and not recorded is the failure: each is counted
// missing and the first one is named; the search reads at most 4096 recorded items ahead):
//   - lidar, per socket (lidar x MSOP/DIFOP; the daemon reads each port on its own socket, so only
//     the order within one port is defined): the UDP payloads sent, byte for byte, against the
//     recording's lidar.pcap datagrams with exactly that source address:port and destination
//     address:port. The sent datagrams are read again from the bundle (the first N routed to that
//     socket), so no payload is held in memory.
//   - imu: the recorder starts imu.xbus with the answer to the first TS_IMU_PULSE it logged in its
//     can.log (bundle/imu_pulse_pairing.hpp). That pulse is found among the pulse frames sent; the
//     bytes compared are those the emulator wrote for the first message paired with that pulse or
//     a later one, from the start of its chunk (the line bytes before the message, then the
//     message) to the end of the last message sent. The recording's imu.xbus must begin with
//     exactly those bytes (or with them minus that first chunk's leading line bytes, for a recorder
//     that starts at the message's preamble); bytes after them are reported as extra.
//   - can: every ts->host frame sent (can.log's, then the TS_CAM_FIRED answers where they fell),
//     id, flags, DLC and data bytes, against the ts->host frames of the recording's can.log.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "armap/bundle/bundle_reader.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/replay/imu_stream.hpp"
#include "armap/replay/lidar_routes.hpp"
#include "armap/replay/replay_summary.hpp"

namespace armap::replay {

struct StreamCheck {
  std::string stream;  // "lidar_h/msop", "imu", "can"
  std::string unit;    // "datagrams", "bytes", "frames"
  bool ok = true;
  std::uint64_t sent = 0;   // items sent
  std::uint64_t found = 0;    // of those, found in the recording in order
  std::uint64_t missing = 0;  // sent - found
  std::uint64_t extra = 0;    // recorded items that were not sent
  std::string first_missing;  // the first item sent and not recorded (empty when ok)
  std::string note;
};

struct RecordingCheck {
  std::vector<StreamCheck> streams;
  bool ok() const;
  // "lidar_h/msop: datagram 5 of 6079 ... is not in .../lidar.pcap", or empty.
  std::string first_failure() const;
};

struct RecordingCheckInput {
  std::string bundle_dir;
  bundle::BundleOpenOptions bundle_options;  // as the replay read the bundle (ReplaySession::bundle_open_options)
  const LidarRoutes* routes = nullptr;
  const config::RigConfig* target_rig = nullptr;
  const SentLog* sent = nullptr;
  const ImuStream* imu = nullptr;
  std::string record_dir;
};

RecordingCheck check_recording(const RecordingCheckInput& input);

}  // namespace armap::replay
