// Reads a capture bundle: the rig it was recorded with, its captures, and every record of its
// three streams merged in host-time order.
//
// lidar.pcap and can.log carry host receive times from one clock, so they interleave directly.
// imu.xbus carries none: each MTData2 message is placed at the host time of the pulse that made
// the IMU send it (see imu_pulse_pairing.hpp).
//
// The rules of capture-bundle.md: a stream cut off by a power loss reads back to its last complete
// record and tails() says what each dropped (an incomplete record, a zero fill, garbage). Only the
// streams named in BundleOpenOptions::streams are opened, so a tool that needs only lidar.pcap is
// not stopped by the others. With --rig (options.rig_path) a missing, unreadable or foreign
// manifest is a warning, never a reason to refuse the streams; camera/captures.jsonl with damage or
// unknown statuses is a warning too (no reader needs a capture to read the streams). warnings()
// holds them, one sentence each, for the tool to print.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armap/bundle/imu_pulse_pairing.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/types/capture_event.hpp"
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
  std::uint64_t truncated_tail_bytes = 0;  // tail.bytes
  io::DroppedTail tail;                    // what was dropped after the last complete record
  const char* record_name = "record";      // "line", "message": for describe()

  // "can.log: 65,536 bytes after the last complete line dropped (zero-filled)"; empty if nothing was.
  std::string describe() const;
};

// Which streams a reader opens (BundleOpenOptions::streams).
enum StreamSet : unsigned {
  kLidarStream = 1U << 0,     // lidar.pcap
  kCanStream = 1U << 1,       // can.log
  kImuStream = 1U << 2,       // imu.xbus (paired with can.log's pulses, which it then also reads)
  kCapturesStream = 1U << 3,  // camera/captures.jsonl
  kAllStreams = kLidarStream | kCanStream | kImuStream | kCapturesStream,
};

struct BundleOpenOptions {
  std::string rig_path;            // overrides the rig copied into manifest.json (--rig on every tool)
  unsigned streams = kAllStreams;  // StreamSet bits: the streams to open; the others are not read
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

  // Per opened stream: counts so far and the dropped tail (complete once next() returned false).
  std::vector<StreamTail> tails() const;
  // The tails() that dropped something, described (complete once next() returned false).
  std::vector<std::string> dropped_tails() const;
  // What the reader tolerated: manifest problems under --rig, capture-log damage and statuses.
  const std::vector<std::string>& warnings() const { return warnings_; }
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
  void read_manifest_and_rig(const BundleOpenOptions& options);

  std::optional<Manifest> manifest_;
  unsigned streams_ = kAllStreams;
  std::vector<std::string> warnings_;
  std::vector<CaptureEvent> captures_;
  io::DroppedTail captures_tail_;
  std::unique_ptr<Heads> heads_;
};

}  // namespace armap::bundle
