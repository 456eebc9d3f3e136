// The three stream checks behind check_recording() (recording_check.hpp says what each compares).
#pragma once

#include <string>
#include <vector>

#include "armap/replay/recording_check.hpp"

namespace armap::replay::detail {

std::vector<StreamCheck> check_lidar_recording(const RecordingCheckInput& input);
StreamCheck check_imu_recording(const RecordingCheckInput& input);
StreamCheck check_can_recording(const RecordingCheckInput& input);

// "TS_IMU_PULSE 081#51B34951A0D90800"
std::string describe_can_frame(const struct can_frame& frame, const config::TimeServerIds& ids);

}  // namespace armap::replay::detail
