// Every ring between the daemon's threads, sized from the rig file, allocated once at start.
// Each ring has exactly one producer thread and one consumer thread (named beside it).
#pragma once

#include <cstddef>
#include <memory>

#include "armap/config/rig_config.hpp"
#include "armap/daemon/monitored_ring.hpp"
#include "armap/daemon/notice_ring.hpp"
#include "armap/daemon/stage_items.hpp"

namespace armap::daemon {

struct RingSizes {
  std::size_t lidar_to_pipeline = 4096;   // 2.7 s of both lidars: odometry stalls up to that long are absorbed
  std::size_t imu_to_pipeline = 1024;     // 10 s at 100 Hz
  std::size_t can_to_pipeline = 1024;     // 10 s at ~102 frames/s
  std::size_t lidar_to_recorder = 16384;  // recorder_backlog_s of both lidars (~1500 datagrams/s)
  std::size_t imu_to_recorder = 1024;
  std::size_t can_to_recorder = 2048;
  std::size_t captures = 16;
  std::size_t poses = 256;
  std::size_t previews = 64;
  std::size_t capture_requests = 16;
};

// Power-of-two sizes that hold `backlog_s` seconds of the rig's rates (rig.md "Rates and sizes").
RingSizes ring_sizes_for(const config::RigConfig& rig);

struct DaemonRings {
  explicit DaemonRings(const RingSizes& sizes);

  // receive thread -> pipeline, recorder
  MonitoredRing<LidarDatagramItem> lidar_to_pipeline, lidar_to_recorder;
  // IMU thread -> pipeline (parsed samples), recorder (the bytes as read)
  MonitoredRing<ImuSampleItem> imu_to_pipeline;
  MonitoredRing<ImuBytesItem> imu_to_recorder;
  // time-server thread -> pipeline (PPS, pulses), recorder (every frame, both directions)
  MonitoredRing<CanFrameItem> can_to_pipeline, can_to_recorder;
  // time-server thread -> recorder, DDS thread (a capture's result; the recorder frees the images)
  MonitoredRing<CaptureOutcomePtr> captures_to_recorder;
  MonitoredRing<CaptureOutcome> captures_to_dds;  // without image bytes
  // DDS thread -> time-server thread
  MonitoredRing<CaptureRequestItem> capture_requests;
  // pipeline -> DDS thread
  MonitoredRing<PoseItem> poses;
  MonitoredRing<PreviewItem> previews;
  // each thread -> the supervisor
  NoticeRing receive_notices, imu_notices, time_server_notices, pipeline_notices, recorder_notices, dds_notices;
};

// Fill of the fullest of the recorder's rings, per mille. Any thread may ask (the sizes are
// approximate): the DDS thread does, so a recorder blocked in a slow fsync is seen at once.
std::uint64_t recorder_backlog_permille(const DaemonRings& rings);

}  // namespace armap::daemon
