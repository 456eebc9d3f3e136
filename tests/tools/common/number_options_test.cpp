// Numeric options: plain decimal only, NaN and infinities refused, ranges said with their reason,
// and the value reaching its variable through CLI11 in both --opt value and --opt=value forms.
#include "armap/tools/number_options.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace armap::tools {
namespace {

// The reason `parse` refuses text with, "" when it accepts it.
template <typename Range, typename Parse>
std::string refusal(Parse parse, const std::string& text, const Range& range) {
  try {
    parse(text, range);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
std::string uint_error(const std::string& text, const UintRange& range = {}) { return refusal(parse_uint, text, range); }
std::string real_error(const std::string& text, const RealRange& range = {}) { return refusal(parse_real, text, range); }

// Parses argv (without the program name) with app; returns the ParseError's text, "" on success.
std::string parse(CLI::App& app, std::vector<std::string> args) {
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(NumberOptions, UnsignedIntegersAreDecimalAndWhole) {
  EXPECT_EQ(parse_uint("0", {}), 0u);
  EXPECT_EQ(parse_uint("18446744073709551615", {}), std::numeric_limits<std::uint64_t>::max());
  // CLI11's own conversion reads these as octal, hex, a wrapped -1 or 2^64-1.
  EXPECT_EQ(uint_error("010"), "");
  EXPECT_EQ(parse_uint("010", {}), 10u);
  EXPECT_EQ(uint_error("0x10"), "expected a whole number in decimal digits, got '0x10'");
  EXPECT_EQ(uint_error("-1"), "expected a whole number in decimal digits, got '-1'");
  EXPECT_EQ(uint_error("1e14"), "expected a whole number in decimal digits, got '1e14'");
  EXPECT_EQ(uint_error(" 5"), "expected a whole number in decimal digits, got ' 5'");
  EXPECT_EQ(uint_error(""), "expected a whole number in decimal digits, got ''");
  EXPECT_EQ(uint_error("18446744073709551616", {0, std::numeric_limits<std::uint64_t>::max(), "a seed is a uint64"}),
            "18446744073709551616 is out of range: expected 0 .. 18446744073709551615 (a seed is a uint64)");
}

TEST(NumberOptions, UnsignedRangeIsInclusiveAndExplained) {
  const UintRange ports{1, 65535, "a UDP port"};
  EXPECT_EQ(parse_uint("1", ports), 1u);
  EXPECT_EQ(parse_uint("65535", ports), 65535u);
  EXPECT_EQ(uint_error("0", ports), "0 is out of range: expected 1 .. 65535 (a UDP port)");
  EXPECT_EQ(uint_error("65536", ports), "65536 is out of range: expected 1 .. 65535 (a UDP port)");
}

TEST(NumberOptions, RealsAreFiniteAndInRange) {
  EXPECT_DOUBLE_EQ(parse_real("0.02", {}), 0.02);
  EXPECT_DOUBLE_EQ(parse_real("1e-3", {}), 1e-3);
  EXPECT_DOUBLE_EQ(parse_real("-4.5", {}), -4.5);
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e400"}) {
    EXPECT_EQ(real_error(bad), std::string(bad) + " is not a finite number") << bad;
  }
  EXPECT_EQ(real_error("0x1p3"), "expected a number, got '0x1p3'");
  EXPECT_EQ(real_error("1.5 m"), "expected a number, got '1.5 m'");
  EXPECT_EQ(real_error(""), "expected a number, got ''");
  const RealRange duration{0.0, 3600.0, true, false, "at most an hour"};
  EXPECT_EQ(real_error("0", duration), "0 is out of range: expected 0 < x <= 3600 (at most an hour)");
  EXPECT_EQ(real_error("3600.5", duration), "3600.5 is out of range: expected 0 < x <= 3600 (at most an hour)");
  EXPECT_DOUBLE_EQ(parse_real("3600", duration), 3600.0);
  const RealRange azimuth{0.0, 360.0, false, true, ""};
  EXPECT_DOUBLE_EQ(parse_real("0", azimuth), 0.0);
  EXPECT_EQ(real_error("360", azimuth), "360 is out of range: expected 0 <= x < 360");
}

TEST(NumberOptions, OptionsTakeBothSpellingsAndKeepDefaults) {
  CLI::App app;
  std::uint64_t seed = 1;
  std::uint16_t port = 0;
  double rate = 100.0;
  add_uint_option(app, "--seed", seed, "seed", {});
  add_uint_option(app, "--port", port, "port", {1, 65535, "a UDP port"});
  add_real_option(app, "--rate", rate, "rate", {0.1, 1000.0, false, false, ""});
  EXPECT_EQ(parse(app, {}), "");
  EXPECT_EQ(seed, 1u);
  EXPECT_DOUBLE_EQ(rate, 100.0);
  EXPECT_EQ(parse(app, {"--seed=42", "--port", "2244", "--rate=250.5"}), "");
  EXPECT_EQ(seed, 42u);
  EXPECT_EQ(port, 2244u);
  EXPECT_DOUBLE_EQ(rate, 250.5);
  // --help shows the default and the range.
  EXPECT_NE(app.help().find("--rate NUM=100"), std::string::npos) << app.help();
  EXPECT_NE(app.help().find("[0.1 <= x <= 1000]"), std::string::npos) << app.help();
}

TEST(NumberOptions, BadValuesAreValidationErrorsNamingTheOption) {
  CLI::App app;
  std::uint64_t seed = 1;
  std::uint8_t small = 0;
  double rate = 100.0;
  add_uint_option(app, "-s,--seed", seed, "seed", {0, std::numeric_limits<std::uint64_t>::max(), "a uint64"});
  add_uint_option(app, "--small", small, "u8", {});
  add_real_option(app, "--rate", rate, "rate", {0.1, 1000.0, false, false, "bench rates"});
  EXPECT_EQ(parse(app, {"--seed", "18446744073709551616"}),
            "--seed: 18446744073709551616 is out of range: expected 0 .. 18446744073709551615 (a uint64)");
  EXPECT_EQ(parse(app, {"--rate", "nan"}), "--rate: nan is not a finite number");
  EXPECT_EQ(parse(app, {"--rate=0"}), "--rate: 0 is out of range: expected 0.1 <= x <= 1000 (bench rates)");
  // The range is cut to what the variable holds.
  EXPECT_EQ(parse(app, {"--small", "256"}), "--small: 256 is out of range: expected 0 .. 255");
  EXPECT_EQ(rate, 100.0);
}

}  // namespace
}  // namespace armap::tools
