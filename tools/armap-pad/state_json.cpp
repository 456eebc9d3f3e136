#include "state_json.hpp"

#include <string>

#include "armap/daemon/dds/fields.hpp"
#include "armap/daemon/dds/message_names.hpp"

namespace armap::tools::pad {

namespace dds = daemon::dds;

namespace {

nlohmann::json lidar_json(const armap_msg_LidarHealth& l) {
  return {{"id", std::string(dds::get_string(l.id))},
          {"packets_per_s", l.packets_per_s},
          {"datagrams_received", l.datagrams_received},
          {"drops",
           {{"kernel", l.drops.kernel},
            {"pipeline", l.drops.pipeline},
            {"recorder", l.drops.recorder}}},
          {"sync", dds::lidar_sync_name(l.sync)},
          {"lost_packets", l.lost_packets}};
}

}  // namespace

nlohmann::json state_json(const armap_msg_DaemonState& s) {
  nlohmann::json lidars = nlohmann::json::array();
  for (const armap_msg_LidarHealth& l : dds::view_sequence(s.lidars)) lidars.push_back(lidar_json(l));
  nlohmann::json guidance = nlohmann::json::array();
  for (const armap_msg_GuidanceEntry& g : dds::view_sequence(s.guidance)) {
    guidance.push_back({{"flag", dds::guidance_flag_name(g.flag)},
                        {"reason", std::string(dds::get_string(g.reason))},
                        {"since_host_ns", g.since_host_ns}});
  }
  return {
      {"rig_name", std::string(dds::get_string(s.rig_name))},
      {"seq", s.seq},
      {"host_time_ns", s.host_time_ns},
      {"session", dds::session_state_name(s.session)},
      {"bundle_path", std::string(dds::get_string(s.bundle_path))},
      {"recording_bytes", s.recording_bytes},
      {"recording_duration_s", s.recording_duration_s},
      {"disk_free_bytes", s.disk_free_bytes},
      {"lidars", lidars},
      {"imu",
       {{"state", dds::imu_state_name(s.imu.state)},
        {"samples_per_s", s.imu.samples_per_s},
        {"garbage_bytes", s.imu.garbage_bytes},
        {"stamp_uncertainty_us", s.imu.stamp_uncertainty_us}}},
      {"time_sync",
       {{"pps_seen", s.time_sync.pps_seen},
        {"holdover", s.time_sync.holdover},
        {"gnss_locked", s.time_sync.gnss_locked},
        {"satellites", s.time_sync.satellites},
        {"pulses_per_s", s.time_sync.pulses_per_s},
        {"lost_pulse_frames", s.time_sync.lost_pulse_frames}}},
      {"camera",
       {{"ready", s.camera.ready},
        {"captures_ok", s.camera.captures_ok},
        {"captures_failed", s.camera.captures_failed}}},
      {"odometry",
       {{"sweeps", s.odometry.sweeps},
        {"degenerate", s.odometry.degenerate},
        {"lost", s.odometry.lost},
        {"filter", dds::filter_state_name(s.odometry.filter)}}},
      {"recorder",
       {{"backlog_fraction", s.recorder.backlog_fraction},
        {"fsync_lag_ms", s.recorder.fsync_lag_ms},
        {"write_errors", s.recorder.write_errors}}},
      {"guidance", guidance},
  };
}

}  // namespace armap::tools::pad
