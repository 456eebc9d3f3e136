// The strict scalar syntax of the rig file (core/config/src/scalar_text.hpp) and the did-you-mean
// distance of the reader.
#include "scalar_text.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "yaml_reader.hpp"

namespace armap::config::detail {
namespace {

TEST(ScalarText, Integers) {
  EXPECT_EQ(parse_int("0"), 0);
  EXPECT_EQ(parse_int("6699"), 6699);
  EXPECT_EQ(parse_int("-15"), -15);
  EXPECT_EQ(parse_int("+7"), 7);
  EXPECT_EQ(parse_int("0x080"), 0x80);
  EXPECT_EQ(parse_int("0XE020"), 0xE020);
  EXPECT_EQ(parse_int("0x2e1a"), 0x2e1a);
  for (const char* bad :
       {"", "-", "010", "0x", "0x08G", "-0x10", "1.0", "1e3", "12a", " 1", "1_000", "0o17", "99999999999999999999"}) {
    EXPECT_EQ(parse_int(bad), std::nullopt) << bad;
  }
}

TEST(ScalarText, Doubles) {
  EXPECT_EQ(parse_double("0.4"), 0.4);
  EXPECT_EQ(parse_double("-15"), -15.0);
  EXPECT_EQ(parse_double("+2.5"), 2.5);
  EXPECT_EQ(parse_double("1.5e-3"), 1.5e-3);
  EXPECT_EQ(parse_double(".5"), 0.5);
  for (const char* bad : {"", ".", "-", "inf", ".inf", "nan", "0x1p3", "1e999", "1,5", "1.0.0", "e5"}) {
    EXPECT_EQ(parse_double(bad), std::nullopt) << bad;
  }
}

TEST(ScalarText, DoublesAreWrittenExactlyAndAsFloats) {
  EXPECT_EQ(format_double(25.0), "25.0");
  EXPECT_EQ(format_double(0.4), "0.4");
  EXPECT_EQ(format_double(-0.0005), "-0.0005");
  EXPECT_EQ(format_double(1e-5), "1.0e-05");
  EXPECT_EQ(format_double(1e300), "1.0e+300");
  EXPECT_EQ(format_double(150.0), "150.0");
  EXPECT_EQ(format_double(8388608.0), "8388608.0");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const double v = u(rng) * std::pow(10.0, static_cast<double>(i % 40 - 20));
    EXPECT_EQ(parse_double(format_double(v)), v);
  }
}

TEST(ScalarText, DegreesAreShortAndExact) {
  EXPECT_EQ(format_degrees(deg_to_rad(25.0)), "25.0");
  EXPECT_EQ(format_degrees(deg_to_rad(-90.0)), "-90.0");
  EXPECT_EQ(format_degrees(0.0), "0.0");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-360.0, 360.0);
  for (int i = 0; i < 10000; ++i) {
    // An angle read from a file is deg_to_rad of its text, and comes back bit for bit.
    const double from_file = deg_to_rad(u(rng));
    EXPECT_EQ(deg_to_rad(*parse_double(format_degrees(from_file))), from_file);
    // Any other radian value comes back within an ulp.
    const double arbitrary = u(rng) / 57.0;
    const double back = deg_to_rad(*parse_double(format_degrees(arbitrary)));
    EXPECT_LE(std::abs(back - arbitrary), std::abs(std::nextafter(arbitrary, 2 * arbitrary) - arbitrary));
  }
}

TEST(ScalarText, HexIds) {
  EXPECT_EQ(format_hex(0x80, 3), "0x080");
  EXPECT_EQ(format_hex(0xE020, 4), "0xE020");
  EXPECT_EQ(format_hex(0x2e1a, 4, false), "0x2e1a");
}

TEST(ScalarText, StringsAreQuotedOnlyWhenNeeded) {
  EXPECT_EQ(format_string("lidar_h"), "lidar_h");
  EXPECT_EQ(format_string("RS-16"), "RS-16");
  EXPECT_EQ(format_string("/dev/armap-imu"), "/dev/armap-imu");
  EXPECT_EQ(format_string("192.168.1.200"), "192.168.1.200");
  for (const char* needs_quotes : {"123", "0x10", "1.5", "yes", "No", "null", "~", "a: b", "#c", "-x", "", "a b"}) {
    EXPECT_EQ(format_string(needs_quotes).front(), '"') << needs_quotes;
  }
  EXPECT_EQ(format_string("say \"hi\"\\"), "\"say \\\"hi\\\"\\\\\"");
  EXPECT_EQ(format_string("tab\there"), "\"tab\\x09here\"");
}

TEST(YamlReader, EditDistance) {
  EXPECT_EQ(edit_distance("msop_port", "msop_port"), 0u);
  EXPECT_EQ(edit_distance("msop_prot", "msop_port"), 2u);
  EXPECT_EQ(edit_distance("rpm", "rpmx"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

}  // namespace
}  // namespace armap::config::detail
