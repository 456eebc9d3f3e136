#include "armap/replay/sent_log_files.hpp"

#include <time.h>

#include <filesystem>

#include "armap/io/candump_writer.hpp"
#include "armap/io/file_handle.hpp"
#include "armap/timeserver/can_log_frames.hpp"

namespace armap::replay {

namespace fs = std::filesystem;

namespace {

std::string in_dir(const std::string& dir, const char* name) {
  fs::create_directories(dir);
  return (fs::path(dir) / name).string();
}

HostNs realtime_now() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<HostNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

SentLogFiles::SentLogFiles(const std::string& dir) : dir_(dir), pcap_(in_dir(dir, kSentLidarPcap)) {}

void SentLogFiles::lidar(const io::UdpEndpoint& src, const io::UdpEndpoint& dst, std::span<const std::uint8_t> payload) {
  io::build_udp_frame_into(frame_, src, dst, payload, ip_id_++);
  pcap_.write(realtime_now(), frame_);
}

void SentLogFiles::finish(const std::vector<struct can_frame>& can_frames, const std::vector<std::int64_t>& can_host_ns,
                          const std::vector<xsens::emulator::MeasurementWrite>& imu) {
  pcap_.sync();
  io::CandumpWriter can(in_dir(dir_, kSentCanLog));
  for (std::size_t i = 0; i < can_frames.size(); ++i) {
    can.write(timeserver::to_can_log_record(can_frames[i], i < can_host_ns.size() ? can_host_ns[i] : 0, "replay"));
  }
  can.sync();
  io::FileHandle xbus(in_dir(dir_, kSentImuXbus), io::FileHandle::Mode::kCreate);
  for (const xsens::emulator::MeasurementWrite& w : imu) xbus.write(w.bytes.data(), w.bytes.size());
  xbus.sync();
  xbus.close();
}

}  // namespace armap::replay
