#include "armap/bundle/bundle_writer.hpp"

#include <filesystem>
#include <stdexcept>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/captures_log.hpp"

namespace armap::bundle {

namespace fs = std::filesystem;

BundleWriter::BundleWriter(const std::string& dir, const BundleWriterOptions& options) : dir_(dir) {
  if (fs::exists(fs::path(dir) / kManifest)) {
    throw std::runtime_error(dir + ": already holds a bundle (manifest.json exists); bundles are never rewritten");
  }
  fs::create_directories(fs::path(dir) / kCameraDir);
  manifest_.format_version = kBundleFormatVersion;
  manifest_.software_version = options.software_version;
  manifest_.rig_yaml = options.rig_yaml;
  manifest_.rig_source = options.rig_source;
  manifest_.extra = options.extra;
  manifest_.closing_state = ClosingState::kRecording;
  pcap_ = std::make_unique<io::PcapWriter>((fs::path(dir) / kLidarPcap).string());
  can_ = std::make_unique<io::CandumpWriter>((fs::path(dir) / kCanLog).string());
  imu_ = std::make_unique<AppendFile>((fs::path(dir) / kImuXbus).string());
  captures_ = std::make_unique<AppendFile>((fs::path(dir) / kCapturesJsonl).string());
  refresh_manifest_stats();
  write_manifest((fs::path(dir) / kManifest).string(), manifest_);
}

BundleWriter::~BundleWriter() = default;

void BundleWriter::note_host_time(HostNs host_ns) {
  if (!have_host_time_) {
    manifest_.start_host_ns = manifest_.end_host_ns = host_ns;
    have_host_time_ = true;
    return;
  }
  if (host_ns < manifest_.start_host_ns) manifest_.start_host_ns = host_ns;
  if (host_ns > manifest_.end_host_ns) manifest_.end_host_ns = host_ns;
}

void BundleWriter::write_lidar_frame(HostNs host_ns, std::span<const std::uint8_t> frame) {
  if (closed_) throw std::logic_error("BundleWriter: write after close");
  pcap_->write(host_ns, frame);
  note_host_time(host_ns);
}

void BundleWriter::write_can(const io::CanLogRecord& record) {
  if (closed_) throw std::logic_error("BundleWriter: write after close");
  can_->write(record);
  note_host_time(record.host_ns);
}

void BundleWriter::write_imu_bytes(std::span<const std::uint8_t> bytes, std::uint64_t messages) {
  if (closed_) throw std::logic_error("BundleWriter: write after close");
  imu_->write(bytes);
  imu_messages_ += messages;
}

void BundleWriter::write_capture(const CaptureEvent& capture) {
  if (closed_) throw std::logic_error("BundleWriter: write after close");
  captures_->write(format_capture_line(capture));
  ++captures_written_;
}

void BundleWriter::register_file(const std::string& relative_path, std::uint64_t records) {
  extra_files_[relative_path] = records;
}

void BundleWriter::refresh_manifest_stats() {
  for (const auto& [rel, records] : extra_files_) {
    const fs::path p = fs::path(dir_) / rel;
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    if (ec) throw std::runtime_error(p.string() + ": registered in the manifest but cannot be read: " + ec.message());
    manifest_.files[rel] = {static_cast<std::uint64_t>(size), records};
  }
  manifest_.files[kLidarPcap] = {pcap_->bytes(), pcap_->records()};
  manifest_.files[kCanLog] = {can_->bytes(), can_->records()};
  manifest_.files[kImuXbus] = {imu_->bytes(), imu_messages_};
  manifest_.files[kCapturesJsonl] = {captures_->bytes(), captures_written_};
}

void BundleWriter::sync() {
  pcap_->sync();
  can_->sync();
  imu_->sync();
  captures_->sync();
  refresh_manifest_stats();
  write_manifest((fs::path(dir_) / kManifest).string(), manifest_);
}

void BundleWriter::close() {
  if (closed_) return;
  manifest_.closing_state = ClosingState::kClean;
  sync();
  closed_ = true;
}

}  // namespace armap::bundle
