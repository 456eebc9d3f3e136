#include "armap/xsens/mtdata2_parser.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "armap/io/byte_order.hpp"

namespace armap::xsens {

namespace {

using io::load_be16;
using io::load_be32;

// One real component in any of the four number formats (sensors.md §2.4, XGO fixedpoint.go).
double load_component(const std::uint8_t* p, NumberFormat f) {
  switch (f) {
    case NumberFormat::kFloat32:
      return static_cast<double>(io::load_be_f32(p));
    case NumberFormat::kFixed1220:
      // int32 BE scaled by 2^20; the product is exact in a double.
      return std::ldexp(static_cast<double>(static_cast<std::int32_t>(load_be32(p))), -20);
    case NumberFormat::kFixed1632: {
      // Sent as [b3 b2 b1 b0 b5 b4]: the 32-bit fraction (BE), then the signed 16-bit integer
      // part (BE). The 48-bit value fits a double exactly.
      const std::int64_t integer = static_cast<std::int16_t>(load_be16(p + 4));
      const std::int64_t raw = integer * (std::int64_t{1} << 32) + static_cast<std::int64_t>(load_be32(p));
      return std::ldexp(static_cast<double>(raw), -32);
    }
    case NumberFormat::kFloat64:
      return io::load_be_f64(p);
  }
  return 0.0;
}

enum class Kind : std::uint8_t { kUnknown, kReal, kInteger };

struct TypeInfo {
  Kind kind = Kind::kUnknown;
  Field field = Field::kCount;
  std::uint8_t components = 0;  // kReal
  std::uint8_t size = 0;        // kInteger: exact size; 0 = variable (GnssSatInfo)
};

constexpr TypeInfo real(Field f, std::uint8_t n) { return {Kind::kReal, f, n, 0}; }
constexpr TypeInfo integer(Field f, std::uint8_t size) { return {Kind::kInteger, f, 0, size}; }

TypeInfo type_info(std::uint16_t type) {
  namespace t = data_type;
  switch (type) {
    case t::kTemperature:
      return real(Field::kTemperature, 1);
    case t::kUtcTime:
      return integer(Field::kUtcTime, 12);
    case t::kPacketCounter:
      return integer(Field::kPacketCounter, 2);
    case t::kItow:
      return integer(Field::kItow, 4);
    case t::kSampleTimeFine:
      return integer(Field::kSampleTimeFine, 4);
    case t::kSampleTimeCoarse:
      return integer(Field::kSampleTimeCoarse, 4);
    case t::kQuaternion:
      return real(Field::kQuaternion, 4);
    case t::kRotationMatrix:
      return real(Field::kRotationMatrix, 9);
    case t::kEulerAngles:
      return real(Field::kEulerAngles, 3);
    case t::kBaroPressure:
      return integer(Field::kBaroPressure, 4);
    case t::kDeltaV:
      return real(Field::kDeltaV, 3);
    case t::kAcceleration:
      return real(Field::kAcceleration, 3);
    case t::kFreeAcceleration:
      return real(Field::kFreeAcceleration, 3);
    case t::kAccelerationHr:
      return real(Field::kAccelerationHr, 3);
    case t::kAltitudeEllipsoid:
      return real(Field::kAltitudeEllipsoid, 1);
    case t::kPositionEcef:
      return real(Field::kPositionEcef, 3);
    case t::kLatLon:
      return real(Field::kLatLon, 2);
    case t::kGnssPvtData:
      return integer(Field::kGnssPvtData, 94);
    case t::kGnssSatInfo:
      return integer(Field::kGnssSatInfo, 0);
    case t::kRateOfTurn:
      return real(Field::kRateOfTurn, 3);
    case t::kDeltaQ:
      return real(Field::kDeltaQ, 4);
    case t::kRateOfTurnHr:
      return real(Field::kRateOfTurnHr, 3);
    case t::kMagneticField:
      return real(Field::kMagneticField, 3);
    case t::kVelocityXyz:
      return real(Field::kVelocityXyz, 3);
    case t::kStatusByte:
      return integer(Field::kStatusByte, 1);
    case t::kStatusWord:
      return integer(Field::kStatusWord, 4);
    default:
      return {};
  }
}

template <std::size_t N>
void load_components(Components<N>& out, const std::uint8_t* p, std::uint16_t id) {
  out.format = number_format_of(id);
  out.frame = coordinate_frame_of(id);
  const std::size_t step = component_bytes(out.format);
  for (std::size_t i = 0; i < N; ++i) out.value[i] = load_component(p + i * step, out.format);
}

void store_real(Mtdata2Values& v, Field f, const std::uint8_t* p, std::uint16_t id) {
  switch (f) {
    case Field::kTemperature:
      load_components(v.temperature_c, p, id);
      break;
    case Field::kQuaternion:
      load_components(v.quaternion, p, id);
      break;
    case Field::kRotationMatrix:
      load_components(v.rotation_matrix, p, id);
      break;
    case Field::kEulerAngles:
      load_components(v.euler_angles_deg, p, id);
      break;
    case Field::kDeltaV:
      load_components(v.delta_v_m_s, p, id);
      break;
    case Field::kAcceleration:
      load_components(v.acceleration_m_s2, p, id);
      break;
    case Field::kFreeAcceleration:
      load_components(v.free_acceleration_m_s2, p, id);
      break;
    case Field::kAccelerationHr:
      load_components(v.acceleration_hr_m_s2, p, id);
      break;
    case Field::kAltitudeEllipsoid:
      load_components(v.altitude_ellipsoid_m, p, id);
      break;
    case Field::kPositionEcef:
      load_components(v.position_ecef_m, p, id);
      break;
    case Field::kLatLon:
      load_components(v.lat_lon_deg, p, id);
      break;
    case Field::kRateOfTurn:
      load_components(v.rate_of_turn_rad_s, p, id);
      break;
    case Field::kDeltaQ:
      load_components(v.delta_q, p, id);
      break;
    case Field::kRateOfTurnHr:
      load_components(v.rate_of_turn_hr_rad_s, p, id);
      break;
    case Field::kMagneticField:
      load_components(v.magnetic_field_au, p, id);
      break;
    case Field::kVelocityXyz:
      load_components(v.velocity_m_s, p, id);
      break;
    default:
      break;
  }
}

void load_pvt(GnssPvtData& g, const std::uint8_t* p) {
  auto i32 = [&](std::size_t o) { return static_cast<std::int32_t>(load_be32(p + o)); };
  g.itow_ms = load_be32(p);
  g.year = load_be16(p + 4);
  g.month = p[6];
  g.day = p[7];
  g.hour = p[8];
  g.minute = p[9];
  g.second = p[10];
  g.valid = p[11];
  g.time_accuracy_ns = load_be32(p + 12);
  g.nano_ns = i32(16);
  g.fix_type = p[20];
  g.flags = p[21];
  g.num_sv = p[22];
  g.reserved1 = p[23];
  g.lon_1e7_deg = i32(24);
  g.lat_1e7_deg = i32(28);
  g.height_mm = i32(32);
  g.height_msl_mm = i32(36);
  g.horizontal_accuracy_mm = load_be32(p + 40);
  g.vertical_accuracy_mm = load_be32(p + 44);
  g.vel_north_mm_s = i32(48);
  g.vel_east_mm_s = i32(52);
  g.vel_down_mm_s = i32(56);
  g.ground_speed_mm_s = i32(60);
  g.heading_motion_1e5_deg = i32(64);
  g.speed_accuracy_mm_s = load_be32(p + 68);
  g.heading_accuracy = load_be32(p + 72);
  g.heading_vehicle_1e5_deg = load_be32(p + 76);
  for (std::size_t k = 0; k < g.dop_0_01.size(); ++k) g.dop_0_01[k] = load_be16(p + 80 + 2 * k);
}

void store_integer(Mtdata2Values& v, Field f, const std::uint8_t* p) {
  switch (f) {
    case Field::kPacketCounter:
      v.packet_counter = load_be16(p);
      break;
    case Field::kSampleTimeFine:
      v.sample_time_fine = load_be32(p);
      break;
    case Field::kSampleTimeCoarse:
      v.sample_time_coarse_s = load_be32(p);
      break;
    case Field::kItow:
      v.itow_ms = load_be32(p);
      break;
    case Field::kBaroPressure:
      v.baro_pressure_pa = load_be32(p);
      break;
    case Field::kStatusByte:
      v.status_byte = p[0];
      break;
    case Field::kStatusWord:
      v.status_word = load_be32(p);
      break;
    case Field::kUtcTime:
      v.utc_time.nanoseconds = load_be32(p);
      v.utc_time.year = load_be16(p + 4);
      v.utc_time.month = p[6];
      v.utc_time.day = p[7];
      v.utc_time.hour = p[8];
      v.utc_time.minute = p[9];
      v.utc_time.second = p[10];
      v.utc_time.flags = p[11];
      break;
    case Field::kGnssPvtData:
      load_pvt(v.gnss_pvt, p);
      break;
    case Field::kGnssSatInfo:
      v.gnss_sat_info.itow_ms = load_be32(p);
      v.gnss_sat_info.num_svs = p[4];
      v.gnss_sat_info.reserved = {p[5], p[6], p[7]};
      break;
    default:
      break;
  }
}

void note_problem(Mtdata2Result& r, Mtdata2Status s, std::uint16_t id, std::size_t offset, std::size_t size,
                  std::size_t expected) {
  if (r.status != Mtdata2Status::kOk) return;
  r.status = s;
  r.data_id = id;
  r.offset = static_cast<std::uint16_t>(offset);
  r.size = static_cast<std::uint16_t>(size);
  r.expected_size = static_cast<std::uint16_t>(expected);
}

}  // namespace

Mtdata2Result parse_mtdata2(std::span<const std::uint8_t> payload, Mtdata2Values& values) {
  values.present = 0;
  Mtdata2Result r;
  const std::uint8_t* data = payload.data();
  const std::size_t n = payload.size();
  std::size_t off = 0;
  while (off < n) {
    if (n - off < 3) {
      const std::uint16_t id = n - off == 2 ? load_be16(data + off) : 0;
      note_problem(r, Mtdata2Status::kTruncatedHeader, id, off, 0, 0);
      break;
    }
    const std::uint16_t id = load_be16(data + off);
    const std::size_t size = data[off + 2];
    const std::uint8_t* body = data + off + 3;
    if (n - off - 3 < size) {
      note_problem(r, Mtdata2Status::kTruncatedData, id, off, size, 0);
      break;
    }
    const TypeInfo info = type_info(data_type_of(id));
    switch (info.kind) {
      case Kind::kUnknown:
        ++r.unknown_packets;
        break;
      case Kind::kReal: {
        const std::size_t expected = info.components * component_bytes(number_format_of(id));
        if (size != expected) {
          note_problem(r, Mtdata2Status::kSizeMismatch, id, off, size, expected);
          ++r.bad_packets;
          break;
        }
        store_real(values, info.field, body, id);
        values.present |= field_bit(info.field);
        ++r.packets;
        break;
      }
      case Kind::kInteger: {
        if ((id & 0x000F) != 0) {
          note_problem(r, Mtdata2Status::kBadFormatBits, id, off, size, info.size);
          ++r.bad_packets;
          break;
        }
        const bool size_ok = info.size != 0 ? size == info.size : (size >= 8 && size == 8 + 4 * std::size_t{body[4]});
        if (!size_ok) {
          note_problem(r, Mtdata2Status::kSizeMismatch, id, off, size, info.size);
          ++r.bad_packets;
          break;
        }
        store_integer(values, info.field, body);
        values.present |= field_bit(info.field);
        ++r.packets;
        break;
      }
    }
    off += 3 + size;
  }
  return r;
}

std::string_view mtdata2_status_name(Mtdata2Status s) {
  switch (s) {
    case Mtdata2Status::kOk:
      return "ok";
    case Mtdata2Status::kTruncatedHeader:
      return "truncated packet header";
    case Mtdata2Status::kTruncatedData:
      return "truncated packet data";
    case Mtdata2Status::kSizeMismatch:
      return "size mismatch";
    case Mtdata2Status::kBadFormatBits:
      return "frame/format bits on an integer data type";
  }
  return "?";
}

std::string describe(const Mtdata2Result& r) {
  if (r.ok()) {
    return "ok: " + std::to_string(r.packets) + " packets, " + std::to_string(r.unknown_packets) + " unknown skipped";
  }
  char id_text[8];
  std::snprintf(id_text, sizeof id_text, "0x%04X", static_cast<unsigned>(r.data_id));
  std::string s(mtdata2_status_name(r.status));
  std::string what = std::string(data_type_name(data_type_of(r.data_id)));
  if (what.empty()) what = "unknown";
  s += ": data id ";
  s += id_text;
  s += " (" + what;
  if (r.status == Mtdata2Status::kSizeMismatch && type_info(data_type_of(r.data_id)).kind == Kind::kReal) {
    s += ", ";
    s += number_format_name(number_format_of(r.data_id));
  }
  s += ") at payload offset " + std::to_string(r.offset);
  switch (r.status) {
    case Mtdata2Status::kTruncatedHeader:
      s += ": fewer than 3 header bytes left";
      break;
    case Mtdata2Status::kTruncatedData:
      s += ": size byte says " + std::to_string(r.size) + " bytes, fewer remain";
      break;
    case Mtdata2Status::kSizeMismatch:
      s += " has " + std::to_string(r.size) + " bytes, needs " +
           (r.expected_size != 0 ? std::to_string(r.expected_size) : std::string("8 + 4 x num_svs"));
      break;
    case Mtdata2Status::kBadFormatBits:
      s += ": low id bits must be 0 for this type";
      break;
    case Mtdata2Status::kOk:
      break;
  }
  return s;
}

void Mtdata2Counters::add(const Mtdata2Result& r) {
  ++messages;
  if (r.ok() && r.unknown_packets == 0) ++clean_messages;
  unknown_packets += r.unknown_packets;
  bad_packets += r.bad_packets;
  if (r.status == Mtdata2Status::kTruncatedHeader || r.status == Mtdata2Status::kTruncatedData) ++truncated_messages;
}

}  // namespace armap::xsens
