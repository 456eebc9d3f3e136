// The rig's ImuSample from one decoded MTData2 message (rig.md "IMU behaviour": PacketCounter,
// SampleTimeFine, Quaternion, Acceleration, RateOfTurn, StatusWord). tst_us stays 0: stamping
// from the CAN pulses is the clock's job; sample_time_fine, packet_counter and status_word are
// kept for it.
#pragma once

#include <cstdint>

#include "armap/types/imu_sample.hpp"
#include "armap/xsens/mtdata2_values.hpp"

namespace armap::xsens {

inline constexpr std::uint32_t kRigImuFields = field_bit(Field::kPacketCounter) | field_bit(Field::kSampleTimeFine) |
                                               field_bit(Field::kQuaternion) | field_bit(Field::kAcceleration) |
                                               field_bit(Field::kRateOfTurn) | field_bit(Field::kStatusWord);

struct ImuSampleResult {
  std::uint32_t missing = 0;  // field_bit()s of required fields the message lacked
  // The orientation is in an earth frame other than ENU. rig.md's base frame is x forward,
  // y left, z up, which is the MTi's default ENU convention; NED/NWU also change the sensor frame
  // the vectors are given in, so they are refused rather than silently rotated.
  bool frame_not_enu = false;
  bool ok() const { return missing == 0 && !frame_not_enu; }
};

// Fills every field it has (orientation q0 = w); fields a message lacks keep their previous value.
ImuSampleResult imu_sample_from_mtdata2(const Mtdata2Values& v, HostNs host_ns, ImuSample& out,
                                        std::uint32_t required = kRigImuFields);

}  // namespace armap::xsens
