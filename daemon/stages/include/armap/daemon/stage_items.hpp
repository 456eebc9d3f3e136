// What travels between the daemon's threads: fixed-size items that live in the rings' slots, so a
// receive thread fills a slot in place and nothing is allocated per packet, frame or read.
#pragma once

#include <linux/can.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "armap/camera/capture_sequence.hpp"
#include "armap/io/udp_frame.hpp"
#include "armap/types/imu_sample.hpp"
#include "armap/types/time.hpp"

namespace armap::daemon {

// One lidar datagram as received: the kernel's receive stamp, both endpoints, which binding
// (lidar and port role) it came in on, and its bytes. 1500 bytes hold any Ethernet-MTU datagram;
// the RS-16 sends 1248 (net::DatagramBatch cuts larger ones and says so).
struct LidarDatagramItem {
  static constexpr std::size_t kCapacity = 1500;
  HostNs host_ns = 0;  // CLOCK_REALTIME, SO_TIMESTAMPNS
  io::UdpEndpoint src, dst;
  std::uint16_t binding = 0;
  std::uint16_t size = 0;
  std::array<std::uint8_t, kCapacity> bytes;  // uninitialised until filled: the slot is reused
};

// Bytes read from the IMU's serial port in measurement state, exactly as read (garbage included).
// Mti3Session reads at most 4096 bytes at a time (its read buffer).
struct ImuBytesItem {
  static constexpr std::size_t kCapacity = 4096;
  HostNs host_ns = 0;  // CLOCK_REALTIME at the read
  std::uint16_t size = 0;
  std::array<std::uint8_t, kCapacity> bytes;
};

// One MTData2 sample as the session parsed it (no TST yet: the pipeline stamps it).
struct ImuSampleItem {
  HostNs host_ns = 0;  // CLOCK_REALTIME at the read, the clock of the CAN frames' stamps
  ImuSample sample;
};

// One frame of the time-server bus, either direction.
struct CanFrameItem {
  HostNs host_ns = 0;  // kernel receive stamp, or the send time for frames the host sent
  struct can_frame frame {};
  bool sent_by_host = false;
};

// A capture request from the pad (the DDS thread) to the time-server thread.
struct CaptureRequestItem {
  std::uint64_t request_id = 0;
};

// A finished capture: to the recorder (images and the captures.jsonl line) and, without the image
// bytes, to the DDS thread (the pad's answer). Allocated by the time-server thread once per
// capture (seconds apart), never per packet.
struct CaptureOutcome {
  std::uint64_t request_id = 0;
  camera::CaptureResult result;
};
using CaptureOutcomePtr = std::unique_ptr<CaptureOutcome>;

// A pose of the online odometry, from the pipeline to the DDS thread.
struct PoseItem {
  std::uint64_t sweep = 0;
  TstUs tst_us = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  std::uint8_t health = 0;  // odometry::Health
  std::uint32_t flags = 0;  // odometry::OdometryFlag bits
  double speed_m_s = 0;
  double yaw_rate_rad_s = 0;
  HostNs last_packet_host_ns = 0;  // kernel receive time of the sweep's newest datagram
  HostNs measured_host_ns = 0;     // when the sweep's last point was measured, on the host clock (0: no model yet)
  HostNs done_host_ns = 0;         // CLOCK_REALTIME when the pose was ready
};

// A handful of decimated map points of one sweep (map preview: the pad draws coverage).
struct PreviewItem {
  static constexpr std::size_t kCapacity = 512;
  TstUs tst_us = 0;
  std::uint16_t count = 0;
  std::array<float, 3 * kCapacity> xyz;
};

}  // namespace armap::daemon
