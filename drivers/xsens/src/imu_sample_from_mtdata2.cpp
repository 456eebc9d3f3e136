#include "armap/xsens/imu_sample_from_mtdata2.hpp"

namespace armap::xsens {

ImuSampleResult imu_sample_from_mtdata2(const Mtdata2Values& v, HostNs host_ns, ImuSample& out,
                                        std::uint32_t required) {
  ImuSampleResult r;
  r.missing = required & ~v.present;
  out.tst_us = 0;
  out.host_ns = host_ns;
  if (v.has(Field::kPacketCounter)) out.packet_counter = v.packet_counter;
  if (v.has(Field::kSampleTimeFine)) out.sample_time_fine = v.sample_time_fine;
  if (v.has(Field::kStatusWord)) out.status_word = v.status_word;
  if (v.has(Field::kQuaternion)) {
    const auto& q = v.quaternion;
    if (q.frame != CoordinateFrame::kEnu) r.frame_not_enu = true;
    out.orientation = Eigen::Quaterniond(q.value[0], q.value[1], q.value[2], q.value[3]);
  }
  if (v.has(Field::kAcceleration)) {
    const auto& a = v.acceleration_m_s2;
    if (a.frame != CoordinateFrame::kEnu) r.frame_not_enu = true;
    out.accel_m_s2 = Eigen::Vector3d(a.value[0], a.value[1], a.value[2]);
  }
  if (v.has(Field::kRateOfTurn)) {
    const auto& w = v.rate_of_turn_rad_s;
    if (w.frame != CoordinateFrame::kEnu) r.frame_not_enu = true;
    out.gyro_rad_s = Eigen::Vector3d(w.value[0], w.value[1], w.value[2]);
  }
  return r;
}

}  // namespace armap::xsens
