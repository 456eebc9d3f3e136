// Golden test on real Xbus captures (einride/xsens-go testdata 1..5, an MTi-G-710; SOURCE.md):
// every value of every MTData2 packet we decode equals the value the Go library printed, exactly
// for fixed-point and float64 data, and to float32 for float32 data (the Go library prints some
// float32 fields in float32's shortest form). Over the whole streams in ARMAP_SHARED_DATA (skipped
// when absent), and over the committed excerpt of their first messages (data/einride/SOURCE.md),
// which every clone has.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "armap/xsens/data_id.hpp"
#include "armap/xsens/mtdata2_parser.hpp"
#include "armap/xsens/output_configuration.hpp"
#include "armap/io/byte_order.hpp"
#include "armap/io/xbus_framer.hpp"
#include "golden_text.hpp"

namespace armap::xsens {
namespace {

using testing::GoldenBlock;
using testing::GoldenEntry;
using testing::read_golden;
using testing::split_name;

// Where a set's files are: the whole streams (100 messages each) or the committed excerpt.
struct GoldenSource {
  bool committed = false;
  int set = 1;
};

std::string source_name(const ::testing::TestParamInfo<GoldenSource>& info) {
  return std::string(info.param.committed ? "Excerpt" : "Whole") + std::to_string(info.param.set);
}

std::optional<std::filesystem::path> set_dir(const GoldenSource& g) {
  const char* root = std::getenv(g.committed ? "ARMAP_SOURCE_DIR" : "ARMAP_SHARED_DATA");
  if (root == nullptr) return std::nullopt;
  const std::filesystem::path p = std::filesystem::path(root) /
                                  (g.committed ? "tests/drivers/xsens/data/einride" : "xsens-mtig710-einride") /
                                  std::to_string(g.set);
  if (!std::filesystem::exists(p / "output.bin")) return std::nullopt;
  return p;
}
std::size_t messages_in(const GoldenSource& g) { return g.committed ? 3 : 100; }

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The Go library's names for the data types, and which of our fields they are.
struct GoldenType {
  std::uint16_t type;
  Field field;
};
const std::map<std::string, GoldenType>& golden_types() {
  namespace t = data_type;
  static const std::map<std::string, GoldenType> m = {
      {"PacketCounter", {t::kPacketCounter, Field::kPacketCounter}},
      {"SampleTimeFine", {t::kSampleTimeFine, Field::kSampleTimeFine}},
      {"SampleTimeCoarse", {t::kSampleTimeCoarse, Field::kSampleTimeCoarse}},
      {"UTCTime", {t::kUtcTime, Field::kUtcTime}},
      {"StatusWord", {t::kStatusWord, Field::kStatusWord}},
      {"StatusByte", {t::kStatusByte, Field::kStatusByte}},
      {"BaroPressure", {t::kBaroPressure, Field::kBaroPressure}},
      {"GNSSPVTData", {t::kGnssPvtData, Field::kGnssPvtData}},
      {"GNSSSatInfo", {t::kGnssSatInfo, Field::kGnssSatInfo}},
      {"Temperature", {t::kTemperature, Field::kTemperature}},
      {"Quaternion", {t::kQuaternion, Field::kQuaternion}},
      {"RotationMatrix", {t::kRotationMatrix, Field::kRotationMatrix}},
      {"EulerAngles", {t::kEulerAngles, Field::kEulerAngles}},
      {"DeltaV", {t::kDeltaV, Field::kDeltaV}},
      {"Acceleration", {t::kAcceleration, Field::kAcceleration}},
      {"FreeAcceleration", {t::kFreeAcceleration, Field::kFreeAcceleration}},
      {"AltitudeEllipsoid", {t::kAltitudeEllipsoid, Field::kAltitudeEllipsoid}},
      {"PositionECEF", {t::kPositionEcef, Field::kPositionEcef}},
      {"LatLon", {t::kLatLon, Field::kLatLon}},
      {"RateOfTurn", {t::kRateOfTurn, Field::kRateOfTurn}},
      {"DeltaQ", {t::kDeltaQ, Field::kDeltaQ}},
      {"MagneticField", {t::kMagneticField, Field::kMagneticField}},
      {"VelocityXYZ", {t::kVelocityXyz, Field::kVelocityXyz}},
  };
  return m;
}

std::optional<NumberFormat> golden_format(const std::vector<std::string>& args) {
  for (const auto& a : args) {
    if (a == "Float32") return NumberFormat::kFloat32;
    if (a == "FP1220") return NumberFormat::kFixed1220;
    if (a == "FP1632") return NumberFormat::kFixed1632;
    if (a == "Float64") return NumberFormat::kFloat64;
  }
  return std::nullopt;
}
std::optional<CoordinateFrame> golden_frame(const std::vector<std::string>& args) {
  for (const auto& a : args) {
    if (a == "EastNorthUp") return CoordinateFrame::kEnu;
    if (a == "NorthEastDown") return CoordinateFrame::kNed;
    if (a == "NorthWestUp") return CoordinateFrame::kNwu;
  }
  return std::nullopt;
}

// Components the Go library prints, by key; a single bare value has key "".
std::vector<std::string> component_keys(Field f) {
  switch (f) {
    case Field::kQuaternion:
    case Field::kDeltaQ:
      return {"Q0", "Q1", "Q2", "Q3"};
    case Field::kRotationMatrix:
      return {"A", "B", "C", "D", "E", "F", "G", "H", "I"};
    case Field::kLatLon:
      return {"Lat", "Lon"};
    case Field::kTemperature:
    case Field::kAltitudeEllipsoid:
      return {""};
    default:
      return {"X", "Y", "Z"};
  }
}

template <std::size_t N>
void expect_components(const Components<N>& c, const GoldenEntry& e, const std::string& where) {
  const auto keys = component_keys(golden_types().at(split_name(e.name).first).field);
  ASSERT_EQ(e.lines.size(), N) << where;
  ASSERT_EQ(keys.size(), N) << where;
  for (std::size_t i = 0; i < N; ++i) {
    const std::string& text = e.lines[i].value;
    EXPECT_EQ(e.lines[i].key, keys[i]) << where;
    if (c.format == NumberFormat::kFloat32) {
      // The value is a float32; the golden text reads back to that float32 whichever shortest
      // form (float64's or float32's) the Go library printed.
      EXPECT_EQ(std::strtof(text.c_str(), nullptr), static_cast<float>(c.value[i])) << where << " " << keys[i];
      EXPECT_EQ(static_cast<double>(static_cast<float>(c.value[i])), c.value[i]) << where;
    } else {
      EXPECT_EQ(std::strtod(text.c_str(), nullptr), c.value[i]) << where << " " << keys[i] << " " << text;
    }
  }
}

std::uint64_t u(const std::string& s, int base = 10) { return std::strtoull(s.c_str(), nullptr, base); }
std::int64_t i(const std::string& s) { return std::strtoll(s.c_str(), nullptr, 10); }

void expect_utc(const UtcTime& t, const std::string& text, const std::string& where) {
  // RFC 3339 with the fraction's trailing zeros trimmed (Go time.RFC3339Nano).
  int y = 0, mo = 0, d = 0, h = 0, mi = 0, s = 0, consumed = 0;
  ASSERT_EQ(std::sscanf(text.c_str(), "%d-%d-%dT%d:%d:%d%n", &y, &mo, &d, &h, &mi, &s, &consumed), 6) << where;
  std::uint32_t ns = 0;
  if (text[static_cast<std::size_t>(consumed)] == '.') {
    std::string frac = text.substr(static_cast<std::size_t>(consumed) + 1);
    frac = frac.substr(0, frac.find('Z'));
    frac.resize(9, '0');
    ns = static_cast<std::uint32_t>(u(frac));
  }
  EXPECT_EQ(t.year, y) << where;
  EXPECT_EQ(t.month, mo) << where;
  EXPECT_EQ(t.day, d) << where;
  EXPECT_EQ(t.hour, h) << where;
  EXPECT_EQ(t.minute, mi) << where;
  EXPECT_EQ(t.second, s) << where;
  EXPECT_EQ(t.nanoseconds, ns) << where;
}

void expect_keyed(const GoldenEntry& e, const std::vector<std::pair<std::string, std::int64_t>>& expected,
                  const std::string& where) {
  ASSERT_EQ(e.lines.size(), expected.size()) << where;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(e.lines[k].key, expected[k].first) << where;
    EXPECT_EQ(i(e.lines[k].value), expected[k].second) << where << " " << expected[k].first;
  }
}

void expect_entry(const Mtdata2Values& v, const GoldenEntry& e, const std::string& where) {
  const auto [base, args] = split_name(e.name);
  const GoldenType& gt = golden_types().at(base);
  ASSERT_TRUE(v.has(gt.field)) << where << ": " << e.name << " not decoded";
  const std::string& first = e.lines.empty() ? std::string() : e.lines[0].value;
  switch (gt.field) {
    case Field::kPacketCounter:
      EXPECT_EQ(v.packet_counter, u(first)) << where;
      break;
    case Field::kSampleTimeFine:
      EXPECT_EQ(v.sample_time_fine, u(first)) << where;
      break;
    case Field::kSampleTimeCoarse:
      EXPECT_EQ(v.sample_time_coarse_s, u(first)) << where;
      break;
    case Field::kBaroPressure:
      EXPECT_EQ(v.baro_pressure_pa, u(first)) << where;
      break;
    case Field::kStatusWord:
      ASSERT_EQ(first.size(), 32u) << where;
      EXPECT_EQ(v.status_word, u(first, 2)) << where;
      break;
    case Field::kStatusByte:
      ASSERT_EQ(first.size(), 8u) << where;
      EXPECT_EQ(v.status_byte, u(first, 2)) << where;
      break;
    case Field::kUtcTime:
      expect_utc(v.utc_time, first, where);
      break;
    case Field::kGnssPvtData: {
      const GnssPvtData& g = v.gnss_pvt;
      expect_keyed(e,
                   {{"ITOW", g.itow_ms},
                    {"Year", g.year},
                    {"Month", g.month},
                    {"Day", g.day},
                    {"Hour", g.hour},
                    {"Min", g.minute},
                    {"Sec", g.second},
                    {"Valid", g.valid},
                    {"TAcc", g.time_accuracy_ns},
                    {"Nano", g.nano_ns},
                    {"FixType", g.fix_type},
                    {"Flags", g.flags},
                    {"NumSV", g.num_sv},
                    {"Reserved1", g.reserved1},
                    {"Lon", g.lon_1e7_deg},
                    {"Lat", g.lat_1e7_deg},
                    {"Height", g.height_mm},
                    {"HMSL", g.height_msl_mm},
                    {"HAcc", g.horizontal_accuracy_mm},
                    {"VAcc", g.vertical_accuracy_mm},
                    {"VelN", g.vel_north_mm_s},
                    {"VelE", g.vel_east_mm_s},
                    {"VelD", g.vel_down_mm_s},
                    {"GSpeed", g.ground_speed_mm_s},
                    {"HeadMot", g.heading_motion_1e5_deg},
                    {"SAcc", g.speed_accuracy_mm_s},
                    {"HeadAcc", g.heading_accuracy},
                    {"HeadVeh", g.heading_vehicle_1e5_deg},
                    {"GDOP", g.dop_0_01[0]},
                    {"PDOP", g.dop_0_01[1]},
                    {"TDOP", g.dop_0_01[2]},
                    {"VDOP", g.dop_0_01[3]},
                    {"HDOP", g.dop_0_01[4]},
                    {"NDOP", g.dop_0_01[5]},
                    {"EDOP", g.dop_0_01[6]}},
                   where);
      break;
    }
    case Field::kGnssSatInfo: {
      const GnssSatInfo& s = v.gnss_sat_info;
      expect_keyed(e,
                   {{"ITOW", s.itow_ms},
                    {"NumSVS", s.num_svs},
                    {"Res1", s.reserved[0]},
                    {"Res2", s.reserved[1]},
                    {"Res3", s.reserved[2]}},
                   where);
      break;
    }
    case Field::kTemperature:
      expect_components(v.temperature_c, e, where);
      break;
    case Field::kQuaternion:
      expect_components(v.quaternion, e, where);
      break;
    case Field::kRotationMatrix:
      expect_components(v.rotation_matrix, e, where);
      break;
    case Field::kEulerAngles:
      expect_components(v.euler_angles_deg, e, where);
      break;
    case Field::kDeltaV:
      expect_components(v.delta_v_m_s, e, where);
      break;
    case Field::kAcceleration:
      expect_components(v.acceleration_m_s2, e, where);
      break;
    case Field::kFreeAcceleration:
      expect_components(v.free_acceleration_m_s2, e, where);
      break;
    case Field::kAltitudeEllipsoid:
      expect_components(v.altitude_ellipsoid_m, e, where);
      break;
    case Field::kPositionEcef:
      expect_components(v.position_ecef_m, e, where);
      break;
    case Field::kLatLon:
      expect_components(v.lat_lon_deg, e, where);
      break;
    case Field::kRateOfTurn:
      expect_components(v.rate_of_turn_rad_s, e, where);
      break;
    case Field::kDeltaQ:
      expect_components(v.delta_q, e, where);
      break;
    case Field::kMagneticField:
      expect_components(v.magnetic_field_au, e, where);
      break;
    case Field::kVelocityXyz:
      expect_components(v.velocity_m_s, e, where);
      break;
    default:
      FAIL() << where << ": no comparison for " << e.name;
  }
}

std::string hex(const std::uint8_t* p, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t k = 0; k < n; ++k) {
    s += digits[p[k] >> 4];
    s += digits[p[k] & 15];
  }
  return s;
}

class Mtdata2Golden : public ::testing::TestWithParam<GoldenSource> {};

TEST_P(Mtdata2Golden, EveryValueOfEveryMessageMatchesTheGoldenText) {
  const auto dir = set_dir(GetParam());
  if (!dir && GetParam().committed) FAIL() << "the committed excerpt is missing under ARMAP_SOURCE_DIR";
  if (!dir) GTEST_SKIP() << "ARMAP_SHARED_DATA/xsens-mtig710-einride is absent";
  const auto& set = *dir;
  const auto bytes = read_bytes(set / "output.bin");
  const auto blocks = read_golden((set / "output.golden").string());
  std::ifstream hex_lines(set / "messages.golden");

  io::XbusFramer framer;
  framer.push(bytes);
  framer.finish();
  io::XbusMessage msg;
  Mtdata2Values values;
  std::size_t index = 0;
  std::size_t compared_values = 0;
  while (framer.next(msg)) {
    const std::string where = "set " + std::to_string(GetParam().set) + " message " + std::to_string(index);
    ASSERT_EQ(msg.mid, 0x36) << where;
    ASSERT_LT(index, blocks.size()) << where;
    // messages.golden holds each whole frame in hex: the framer cut the stream where the Go library did.
    std::string line;
    ASSERT_TRUE(std::getline(hex_lines, line)) << where;
    const std::size_t frame_bytes = msg.payload.size() + (msg.payload.size() >= 255 ? 7 : 5);
    EXPECT_EQ(line, hex(bytes.data() + msg.stream_offset, frame_bytes)) << where;

    const Mtdata2Result r = parse_mtdata2(msg.payload, values);
    ASSERT_TRUE(r.ok()) << where << ": " << describe(r);
    EXPECT_EQ(r.unknown_packets, 0) << where;
    const GoldenBlock& block = blocks[index];
    ASSERT_EQ(r.packets, block.size()) << where;

    // Packets in wire order against entries in golden order, with the format and frame bits.
    std::size_t off = 0;
    for (const GoldenEntry& e : block) {
      const std::uint16_t id = io::load_be16(msg.payload.data() + off);
      off += 3 + msg.payload[off + 2];
      const auto [base, args] = split_name(e.name);
      ASSERT_TRUE(golden_types().count(base)) << where << ": unexpected golden name " << e.name;
      EXPECT_EQ(data_type_of(id), golden_types().at(base).type) << where << " " << e.name;
      if (auto f = golden_format(args)) {
        EXPECT_EQ(number_format_of(id), *f) << where << " " << e.name;
      }
      if (auto fr = golden_frame(args)) {
        EXPECT_EQ(coordinate_frame_of(id), *fr) << where << " " << e.name;
      }
      expect_entry(values, e, where + " " + e.name);
      compared_values += std::max<std::size_t>(e.lines.size(), 1);
    }
    ++index;
  }
  EXPECT_EQ(index, messages_in(GetParam()));
  EXPECT_EQ(index, blocks.size());
  EXPECT_EQ(framer.garbage_bytes(), 0u);
  EXPECT_EQ(framer.bad_checksums(), 0u);
  EXPECT_EQ(framer.truncated_tail_bytes(), 0u);
  std::string extra;
  EXPECT_FALSE(std::getline(hex_lines, extra) && !extra.empty());
  RecordProperty("compared_values", static_cast<int>(compared_values));
  EXPECT_GE(compared_values, 10 * index);  // every set's messages carry 10 values or more
}

TEST_P(Mtdata2Golden, OutputConfigurationMatchesTheGoldenText) {
  const auto dir = set_dir(GetParam());
  if (!dir && GetParam().committed) FAIL() << "the committed excerpt is missing under ARMAP_SOURCE_DIR";
  if (!dir) GTEST_SKIP() << "ARMAP_SHARED_DATA/xsens-mtig710-einride is absent";
  const auto& set = *dir;
  const auto bytes = read_bytes(set / "outputconfig.bin");
  const auto blocks = read_golden((set / "outputconfig.golden").string());
  ASSERT_EQ(blocks.size(), 1u);
  const GoldenBlock& block = blocks[0];

  OutputConfiguration config;
  const auto r = parse_output_configuration(bytes, config);
  ASSERT_TRUE(r.ok()) << describe(r);
  ASSERT_EQ(config.count, block.size());
  for (std::size_t k = 0; k < block.size(); ++k) {
    const auto [base, args] = split_name(block[k].name);
    ASSERT_TRUE(golden_types().count(base)) << block[k].name;
    const OutputEntry& entry = config.entries[k];
    EXPECT_EQ(data_type_of(entry.data_id), golden_types().at(base).type) << block[k].name;
    if (auto f = golden_format(args)) {
      EXPECT_EQ(number_format_of(entry.data_id), *f) << block[k].name;
    }
    if (auto fr = golden_frame(args)) {
      EXPECT_EQ(coordinate_frame_of(entry.data_id), *fr) << block[k].name;
    }
    ASSERT_EQ(block[k].lines.size(), 1u);
    const std::string& rate = block[k].lines[0].value;
    if (rate == "Max") {
      EXPECT_EQ(entry.rate_hz, kRateEveryMessage) << block[k].name;
    } else {
      ASSERT_EQ(rate.substr(rate.size() - 3), " Hz") << rate;
      EXPECT_EQ(entry.rate_hz, u(rate)) << block[k].name;
    }
  }
  // And back to the same bytes.
  std::vector<std::uint8_t> encoded(bytes.size());
  EXPECT_EQ(encode_output_configuration(config, encoded), bytes.size());
  EXPECT_EQ(encoded, bytes);
}

INSTANTIATE_TEST_SUITE_P(EinrideCaptures, Mtdata2Golden,
                         ::testing::Values(GoldenSource{false, 1}, GoldenSource{false, 2}, GoldenSource{false, 3},
                                           GoldenSource{false, 4}, GoldenSource{false, 5}),
                         source_name);
// The committed excerpt: no skip, so a clean clone still compares real device bytes.
INSTANTIATE_TEST_SUITE_P(CommittedExcerpt, Mtdata2Golden,
                         ::testing::Values(GoldenSource{true, 1}, GoldenSource{true, 2}, GoldenSource{true, 3},
                                           GoldenSource{true, 4}, GoldenSource{true, 5}),
                         source_name);

}  // namespace
}  // namespace armap::xsens
