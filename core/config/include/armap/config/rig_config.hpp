// The rig file (firmware_config/rig.yaml): the one description of the backpack every program reads.
//
// Angles are degrees in the file and radians here; poses are T_base_sensor. load_rig_config()
// rejects unknown keys, missing keys, wrong types and out-of-range values with a RigConfigError
// whose message reads "FILE:LINE: KEY: what was expected" (KEY is the full dotted path, e.g.
// "lidars[1].msop_port").
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "armap/types/kannala_brandt.hpp"
#include "armap/types/pose.hpp"

namespace armap::config {

class RigConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ReturnMode : std::uint8_t { kStrongest, kLast, kDual };

struct LidarConfig {
  std::string id;     // "lidar_h"
  std::string model;  // "RS-16" (the only model the drivers accept)
  int rpm = 600;      // 300, 600 or 1200
  ReturnMode return_mode = ReturnMode::kStrongest;
  std::string lidar_ip;            // dotted quad, source of the datagrams
  std::string host_ip;             // dotted quad, destination
  std::uint16_t msop_port = 6699;  // source port == destination port
  std::uint16_t difop_port = 7788;
  double range_min_m = 0.4;
  double range_max_m = 150.0;
  double scan_cut_azimuth_rad = 0.0;
  std::array<double, 16> nominal_vertical_angles_rad{};  // by laser index 0..15
  Pose3d T_base_lidar;
};

struct ImuOutput {
  std::string name;           // "RateOfTurn"
  std::uint16_t data_id = 0;  // 0x8020
  std::uint16_t rate_hz = 0;  // 0xFFFF = every packet
};

struct ImuSyncConfig {
  std::string function = "send_latest";  // the only function an MTi-3 offers on In1
  std::string line = "in1";
  std::string polarity = "rising";  // rising | falling | both
  std::uint32_t delay_us = 0;
};

struct ImuConfig {
  std::string id;
  std::string model;   // "MTi-3"
  std::string device;  // "/dev/armap-imu"
  int baud = 115200;
  int output_rate_hz = 100;
  std::vector<ImuOutput> outputs;
  ImuSyncConfig sync;
  int sample_time_fine_hz = 10000;
  Pose3d T_base_imu;
};

using armap::KannalaBrandt;  // types/kannala_brandt.hpp: the model's parameters and its projection

struct LensConfig {
  std::string id;  // "cam0"
  int width = 0;
  int height = 0;
  std::string model;  // "kannala_brandt"
  KannalaBrandt intrinsics;
  Pose3d T_base_cam;  // optical frame: z forward, x right, y down
};

// Where lens images come from: the camera's V4L2 nodes on the rig, or a folder that holds
// camera/<capture id>/lens<k>.jpg (the replayer serves a bundle's images there; desks, tests).
enum class CameraBackendKind : std::uint8_t { kV4l2, kDirectory };

struct CameraConfig {
  std::string id;
  CameraBackendKind backend = CameraBackendKind::kV4l2;  // optional key `backend` (v4l2 | directory)
  std::string directory;                                 // backend: directory
  std::uint16_t usb_vendor_id = 0;
  std::uint16_t usb_product_id = 0;
  std::string v4l2_device;
  int capture_timeout_ms = 3000;
  std::vector<LensConfig> lenses;
};

struct TimeServerIds {
  std::uint16_t pps = 0x080, imu_pulse = 0x081, cam_fired = 0x082, status = 0x083, cam_trigger = 0x090;
};

// How the time server's frames reach the daemon: SocketCAN on the rig, or the UNIX-datagram
// transport of drivers/timeserver (replay, desks without CAN). Optional key `transport`.
enum class CanTransportKind : std::uint8_t { kSocketCan, kUnix };

struct TimeServerConfig {
  std::string can_interface = "can0";
  CanTransportKind transport = CanTransportKind::kSocketCan;
  std::string unix_address = "@armap-can";             // transport: unix, the daemon's end ('@' = abstract)
  std::string unix_peer_address = "@armap-timeserver";  // transport: unix, the time server's end
  int bitrate = 500000;
  TimeServerIds ids;
  int imu_pulse_hz = 100;
  int cam_fire_timeout_ms = 50;
};

// Scheduling of one daemon thread: SCHED_FIFO at rt_priority (1..99), or SCHED_OTHER at 0; pinned
// to `cpus` (empty: any).
struct ThreadConfig {
  int rt_priority = 0;
  std::vector<int> cpus;
};

// The daemon's threads by role (daemon.threads in the rig file; each optional).
struct DaemonThreads {
  ThreadConfig lidar_receive{60, {}};
  ThreadConfig can{58, {}};
  ThreadConfig imu{55, {}};
  ThreadConfig camera{0, {}};
  ThreadConfig pipeline{0, {}};  // odometry: ~10 ms a sweep; SCHED_FIFO there would starve the rest on 2 cores
  ThreadConfig recorder{0, {}};
  ThreadConfig dds{0, {}};
};

struct DaemonConfig {
  std::string bundle_root;
  int udp_receive_buffer_bytes = 8 << 20;
  int dds_domain_id = 0;
  double status_rate_hz = 5;
  int watchdog_period_ms = 2500;
  // Optional keys (rig files older than the daemon load with these defaults):
  std::string dds_interface;          // network interface DDS uses ("lo" on a desk); empty: Cyclone's choice
  // DDS Security on: the daemon's folder made by scripts/dds-security/make-certs.sh (its identity
  // and permissions CAs, governance, certificate, key and permissions); empty: off.
  std::string dds_security;
  bool lock_memory = true;            // mlockall at start
  int fsync_period_ms = 1000;         // the recorder's fsync cadence: at most this much is lost to a power cut
  std::int64_t min_free_disk_mb = 1024;  // below this the bundle is closed cleanly, before the disk is full
  double recorder_backlog_s = 10;     // how many seconds of every stream the recorder's rings hold
  DaemonThreads threads;
};

struct RigConfig {
  int format_version = 1;
  std::string rig_name;
  std::vector<LidarConfig> lidars;
  ImuConfig imu;
  CameraConfig camera;
  TimeServerConfig time_server;
  DaemonConfig daemon;
  std::string source_name;  // file the config was read from (for messages), "<string>" otherwise

  // Index of the lidar with this id, or -1.
  int lidar_index(const std::string& id) const;
};

// Reads and validates a rig file. Throws RigConfigError ("FILE:LINE: KEY: expected ...").
RigConfig load_rig_config(const std::string& path);
// Same, from text already in memory; `source_name` stands in for the file name in messages.
RigConfig parse_rig_config(const std::string& yaml_text, const std::string& source_name);
// Writes a rig file that load_rig_config() reads back to an equal RigConfig (angles in degrees,
// ids in hex). Used for ground_truth/extrinsics.yaml and for copying the rig into a manifest.
std::string emit_rig_yaml(const RigConfig& rig);

const char* to_string(ReturnMode mode);
const char* to_string(CanTransportKind kind);       // "socketcan" | "unix"
const char* to_string(CameraBackendKind kind);      // "v4l2" | "directory"
// Inverse of to_string(): "strongest" | "last" | "dual", or nullopt.
std::optional<ReturnMode> return_mode_from_string(std::string_view text);

}  // namespace armap::config
