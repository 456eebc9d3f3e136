// Reads a capture bundle: the rig it was recorded with, its captures, and every record of its
// three streams merged in host-time order.
//
// lidar.pcap and can.log carry host receive times from one clock, so they interleave directly.
// imu.xbus carries none: each MTData2 message is placed at the host time of the pulse that made
// the IMU send it (see imu_pulse_pairing.hpp). A stream cut off mid-record reads back to its last
// complete record; tails() says how many bytes each stream dropped.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armap/bundle/imu_pulse_pairing.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/core/capture_event.hpp"
#include "armap/io/candump_reader.hpp"
#include "armap/io/candump_writer.hpp"
#include "armap/io/pcap_reader.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/io/xbus_stream.hpp"

namespace armap::bundle {

enum class StreamKind : std::uint8_t { kLidar, kCan, kImu };
const char* to_string(StreamKind kind);

struct LidarRecord {
  io::UdpView udp;       // valid until the next call of next()
  int lidar_index = -1;  // index into rig().lidars, -1 if the addresses match no lidar
  bool is_difop = false;
};

struct ImuRecord {
  io::XbusMessage message;
  bool paired = false;          // an MTData2 whose pulse was found (logged or interpolated)
  std::uint64_t pulse_seq = 0;  // unwrapped
  bool pulse_logged = false;    // the pulse's own CAN frame is in can.log
};

struct BundleRecord {
  StreamKind kind = StreamKind::kLidar;
  HostNs host_ns = 0;
  LidarRecord lidar;
  io::CanLogRecord can;
  ImuRecord imu;
};

struct StreamTail {
  std::string file;
  std::uint64_t records = 0;
  std::uint64_t truncated_tail_bytes = 0;
};

struct BundleOpenOptions {
  std::string rig_path;  // overrides the rig copied into manifest.json (--rig on every tool)
  // false: next() merges only can.log and imu.xbus; the caller reads lidar.pcap itself.
  bool read_lidar = true;
};

class BundleReader {
 public:
  explicit BundleReader(const std::string& dir, const BundleOpenOptions& options = {});
  ~BundleReader();
  BundleReader(const BundleReader&) = delete;
  BundleReader& operator=(const BundleReader&) = delete;

  const std::string& dir() const { return dir_; }
  const config::RigConfig& rig() const { return rig_; }
  // Absent when the bundle has no manifest (a reader needs only the streams and a rig file).
  const std::optional<Manifest>& manifest() const { return manifest_; }
  const std::vector<CaptureEvent>& captures() const { return captures_; }

  // Next record in host-time order; false when every stream is exhausted.
  bool next(BundleRecord& out);

  // Per-stream counts so far and dropped tail bytes (complete once next() returned false).
  std::vector<StreamTail> tails() const;
  std::uint64_t imu_garbage_bytes() const;
  std::uint64_t imu_bad_checksums() const;

 private:
  struct Heads;
  bool fill_lidar_head();
  bool fill_can_head();
  bool fill_imu_head();

  std::string dir_;
  std::string imu_path_;
  config::RigConfig rig_;
  std::optional<Manifest> manifest_;
  std::vector<CaptureEvent> captures_;
  std::uint64_t captures_tail_bytes_ = 0;
  std::unique_ptr<Heads> heads_;
};

}  // namespace armap::bundle
