#include "armap/xsens/emulator/mtdata2_writer.hpp"

#include <cmath>

#include "armap/io/byte_order.hpp"

namespace armap::xsens::emulator {

namespace {

void put_component(std::vector<std::uint8_t>& out, double x, NumberFormat f) {
  std::uint8_t b[8];
  switch (f) {
    case NumberFormat::kFloat32:
      io::store_be_f32(b, static_cast<float>(x));
      out.insert(out.end(), b, b + 4);
      return;
    case NumberFormat::kFixed1220:
      io::store_be32(b, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::llround(std::ldexp(x, 20)))));
      out.insert(out.end(), b, b + 4);
      return;
    case NumberFormat::kFixed1632: {
      const auto raw = static_cast<std::uint64_t>(std::llround(std::ldexp(x, 32)));
      io::store_be32(b, static_cast<std::uint32_t>(raw));            // fraction first
      io::store_be16(b + 4, static_cast<std::uint16_t>(raw >> 32));  // then the integer part
      out.insert(out.end(), b, b + 6);
      return;
    }
    case NumberFormat::kFloat64:
      io::store_be_f64(b, x);
      out.insert(out.end(), b, b + 8);
      return;
  }
}

template <std::size_t N>
void put_components(std::vector<std::uint8_t>& out, const Components<N>& c, NumberFormat f) {
  for (double x : c.value) put_component(out, x, f);
}

void put_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  put_u16(out, static_cast<std::uint16_t>(v >> 16));
  put_u16(out, static_cast<std::uint16_t>(v));
}

}  // namespace

bool mti3_supports(std::uint16_t data_id) {
  namespace t = data_type;
  switch (data_type_of(data_id)) {
    case t::kTemperature:
    case t::kUtcTime:
    case t::kPacketCounter:
    case t::kSampleTimeFine:
    case t::kSampleTimeCoarse:
    case t::kQuaternion:
    case t::kRotationMatrix:
    case t::kEulerAngles:
    case t::kBaroPressure:
    case t::kDeltaV:
    case t::kAcceleration:
    case t::kFreeAcceleration:
    case t::kAccelerationHr:
    case t::kRateOfTurn:
    case t::kDeltaQ:
    case t::kRateOfTurnHr:
    case t::kMagneticField:
    case t::kStatusByte:
    case t::kStatusWord:
      return true;
    default:
      return false;
  }
}

std::size_t write_mtdata2(const OutputConfiguration& outputs, const Mtdata2Values& v, std::vector<std::uint8_t>& out) {
  namespace t = data_type;
  out.clear();
  std::size_t skipped = 0;
  for (const OutputEntry& e : outputs.view()) {
    const std::uint16_t id = e.data_id;
    const NumberFormat f = number_format_of(id);
    const std::size_t start = out.size();
    put_u16(out, id);
    out.push_back(0);  // size, filled below
    switch (data_type_of(id)) {
      case t::kPacketCounter:
        put_u16(out, v.packet_counter);
        break;
      case t::kSampleTimeFine:
        put_u32(out, v.sample_time_fine);
        break;
      case t::kSampleTimeCoarse:
        put_u32(out, v.sample_time_coarse_s);
        break;
      case t::kBaroPressure:
        put_u32(out, v.baro_pressure_pa);
        break;
      case t::kStatusWord:
        put_u32(out, v.status_word);
        break;
      case t::kStatusByte:
        out.push_back(v.status_byte);
        break;
      case t::kUtcTime:
        put_u32(out, v.utc_time.nanoseconds);
        put_u16(out, v.utc_time.year);
        out.insert(out.end(), {v.utc_time.month, v.utc_time.day, v.utc_time.hour, v.utc_time.minute, v.utc_time.second,
                               v.utc_time.flags});
        break;
      case t::kTemperature:
        put_components(out, v.temperature_c, f);
        break;
      case t::kQuaternion:
        put_components(out, v.quaternion, f);
        break;
      case t::kRotationMatrix:
        put_components(out, v.rotation_matrix, f);
        break;
      case t::kEulerAngles:
        put_components(out, v.euler_angles_deg, f);
        break;
      case t::kDeltaV:
        put_components(out, v.delta_v_m_s, f);
        break;
      case t::kAcceleration:
        put_components(out, v.acceleration_m_s2, f);
        break;
      case t::kFreeAcceleration:
        put_components(out, v.free_acceleration_m_s2, f);
        break;
      case t::kAccelerationHr:
        put_components(out, v.acceleration_hr_m_s2, f);
        break;
      case t::kRateOfTurn:
        put_components(out, v.rate_of_turn_rad_s, f);
        break;
      case t::kDeltaQ:
        put_components(out, v.delta_q, f);
        break;
      case t::kRateOfTurnHr:
        put_components(out, v.rate_of_turn_hr_rad_s, f);
        break;
      case t::kMagneticField:
        put_components(out, v.magnetic_field_au, f);
        break;
      default:
        out.resize(start);
        ++skipped;
        continue;
    }
    out[start + 2] = static_cast<std::uint8_t>(out.size() - start - 3);
  }
  return skipped;
}

}  // namespace armap::xsens::emulator
