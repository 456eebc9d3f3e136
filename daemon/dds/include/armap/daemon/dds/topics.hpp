// The names of the daemon's topics (daemon/dds/README.md: types, QoS, who writes). '/' is fine
// in a topic name for both Cyclone and Fast DDS (ROS 2 names every topic "rt/..."), and
// tests/interop reads "armap/state" through Fast DDS.
#pragma once

namespace armap::daemon::dds {

inline constexpr const char* kStateTopic = "armap/state";                    // DaemonState
inline constexpr const char* kPoseTopic = "armap/pose";                      // PoseSample
inline constexpr const char* kMapPreviewTopic = "armap/map_preview";         // MapPreview
inline constexpr const char* kCommandTopic = "armap/command";                // Command
inline constexpr const char* kCommandResultTopic = "armap/command_result";   // CommandResult

}  // namespace armap::daemon::dds
