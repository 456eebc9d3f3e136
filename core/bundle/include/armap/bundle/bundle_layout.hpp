// File names inside a capture bundle (../shared/spec/capture-bundle.md).
#pragma once

namespace armap::bundle {

inline constexpr const char* kLidarPcap = "lidar.pcap";
inline constexpr const char* kImuXbus = "imu.xbus";
inline constexpr const char* kCanLog = "can.log";
inline constexpr const char* kCameraDir = "camera";
inline constexpr const char* kCapturesJsonl = "camera/captures.jsonl";
inline constexpr const char* kManifest = "manifest.json";
inline constexpr const char* kGroundTruthDir = "ground_truth";
inline constexpr const char* kGtTrajectory = "ground_truth/trajectory.tum";
inline constexpr const char* kGtMap = "ground_truth/map.ply";
inline constexpr const char* kGtExtrinsics = "ground_truth/extrinsics.yaml";
inline constexpr const char* kGtDynamic = "ground_truth/dynamic.jsonl";

inline constexpr int kBundleFormatVersion = 1;

}  // namespace armap::bundle
