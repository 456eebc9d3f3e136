// Writes a capture bundle: the streams exactly as they came off the wire, appended record by
// record, and a manifest that says how the session ended. Used by the simulator now and by the
// daemon's recorder later, so both produce the same thing.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "armap/bundle/append_file.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/types/capture_event.hpp"
#include "armap/io/candump_reader.hpp"
#include "armap/io/candump_writer.hpp"
#include "armap/io/pcap_writer.hpp"

namespace armap::bundle {

struct BundleWriterOptions {
  std::string software_version;                     // "armap-sim 0.1.0"
  std::string rig_yaml;                             // the rig file's text, copied into the manifest in full
  std::string rig_source;                           // its path
  nlohmann::json extra = nlohmann::json::object();  // producer-specific manifest fields
};

class BundleWriter {
 public:
  // Creates `dir` (it must not hold a bundle already) and a manifest in state "recording".
  BundleWriter(const std::string& dir, const BundleWriterOptions& options);
  ~BundleWriter();
  BundleWriter(const BundleWriter&) = delete;
  BundleWriter& operator=(const BundleWriter&) = delete;

  // One Ethernet frame of a lidar datagram, host receive time (realtime clock).
  void write_lidar_frame(HostNs host_ns, std::span<const std::uint8_t> frame);
  // One CAN frame seen on the time-server bus (either direction).
  void write_can(const io::CanLogRecord& record);
  // Bytes read from the IMU's serial port; `messages` is how many complete Xbus messages they
  // hold (for the manifest's record count).
  void write_imu_bytes(std::span<const std::uint8_t> bytes, std::uint64_t messages);
  void write_capture(const CaptureEvent& capture);
  // A further file the producer wrote into the bundle itself (ground truth, say): its size is
  // taken at sync/close and listed in the manifest with `records`.
  void register_file(const std::string& relative_path, std::uint64_t records);

  // Puts everything written so far on the disk (fsync of every stream and the manifest).
  void sync();
  // Final sync and a manifest in state "clean". Further writes are errors.
  void close();

  const std::string& dir() const { return dir_; }
  const Manifest& manifest() const { return manifest_; }

 private:
  void note_host_time(HostNs host_ns);
  void refresh_manifest_stats();

  std::string dir_;
  Manifest manifest_;
  std::unique_ptr<io::PcapWriter> pcap_;
  std::unique_ptr<io::CandumpWriter> can_;
  std::unique_ptr<AppendFile> imu_;
  std::unique_ptr<AppendFile> captures_;
  std::map<std::string, std::uint64_t> extra_files_;  // relative path -> records
  std::uint64_t imu_messages_ = 0, captures_written_ = 0;
  bool have_host_time_ = false;
  bool closed_ = false;
};

}  // namespace armap::bundle
