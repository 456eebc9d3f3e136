// What a replay actually sent, as files a person can open (Wireshark, candump tools, the Xbus
// decoder) and the recording check reads: the bytes that left the replayer, after every fault.
//   sent-lidar.pcap  every UDP datagram as sent (lidar routes and foreign senders), Ethernet
//                    frames with the addresses used, stamped with CLOCK_REALTIME at the send;
//   sent-can.log     every ts->host CAN frame handed to the daemon's transport (candump -l);
//   sent-imu.xbus    every byte the MTi-3 emulator wrote in measurement state, in order.
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "armap/io/pcap_writer.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/xsens/emulator/mti3_emulator.hpp"

namespace armap::replay {

inline constexpr const char* kSentLidarPcap = "sent-lidar.pcap";
inline constexpr const char* kSentCanLog = "sent-can.log";
inline constexpr const char* kSentImuXbus = "sent-imu.xbus";

class SentLogFiles {
 public:
  // Creates `dir` if needed and opens sent-lidar.pcap. Throws io::IoError naming the file.
  explicit SentLogFiles(const std::string& dir);

  void lidar(const io::UdpEndpoint& src, const io::UdpEndpoint& dst, std::span<const std::uint8_t> payload);
  // The end of the replay: the CAN frames and the emulator's measurement writes; every file synced.
  void finish(const std::vector<struct can_frame>& can_frames, const std::vector<std::int64_t>& can_host_ns,
              const std::vector<xsens::emulator::MeasurementWrite>& imu);

  const std::string& dir() const { return dir_; }
  std::uint64_t lidar_datagrams() const { return pcap_.records(); }

 private:
  std::string dir_;
  io::PcapWriter pcap_;
  std::vector<std::uint8_t> frame_;
  std::uint16_t ip_id_ = 0;
};

}  // namespace armap::replay
