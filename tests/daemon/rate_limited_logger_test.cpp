// RepeatSuppressor's rule on a virtual clock, and RateLimitedLogger's printed lines: a repeat of a
// key within the period is counted, not printed, and the next printed line of the key carries the
// count.
#include "armap/daemon/rate_limited_logger.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>

#include <chrono>
#include <sstream>
#include <string>
#include <vector>

#include "armap/daemon/repeat_suppressor.hpp"

namespace armap::daemon {
namespace {

using namespace std::chrono_literals;
using Clock = RepeatSuppressor::Clock;

TEST(RepeatSuppressor, CountsRepeatsWithinThePeriodAndReportsThemWithTheNextLine) {
  RepeatSuppressor suppressor(10s);
  const Clock::time_point t0{};
  EXPECT_EQ(suppressor.admit("lidar0.truncated", t0), 0U);
  EXPECT_EQ(suppressor.admit("lidar0.truncated", t0 + 1s), std::nullopt);
  EXPECT_EQ(suppressor.admit("lidar0.truncated", t0 + 9s), std::nullopt);
  EXPECT_EQ(suppressor.pending("lidar0.truncated"), 2U);
  EXPECT_EQ(suppressor.admit("lidar0.truncated", t0 + 10s), 2U);  // the period is over
  EXPECT_EQ(suppressor.pending("lidar0.truncated"), 0U);
  // The period runs from the latest printed line, not from the first.
  EXPECT_EQ(suppressor.admit("lidar0.truncated", t0 + 15s), std::nullopt);
  EXPECT_EQ(suppressor.admit("lidar0.truncated", t0 + 20s), 1U);
  EXPECT_EQ(suppressor.admit("lidar0.truncated", t0 + 40s), 0U);
}

TEST(RepeatSuppressor, KeysAreIndependent) {
  RepeatSuppressor suppressor(10s);
  const Clock::time_point t0{};
  EXPECT_EQ(suppressor.admit("a", t0), 0U);
  EXPECT_EQ(suppressor.admit("b", t0 + 1s), 0U);
  EXPECT_EQ(suppressor.admit("a", t0 + 2s), std::nullopt);
  EXPECT_EQ(suppressor.pending("b"), 0U);
  EXPECT_EQ(suppressor.pending("never seen"), 0U);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(RateLimitedLogger, PrintsTheFirstCountsTheRepeatsAndSaysHowManyWereSuppressed) {
  std::ostringstream out;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_st>(out);
  sink->set_pattern("%l %v");
  auto logger = std::make_shared<spdlog::logger>("test", sink);
  Clock::time_point now{};
  RateLimitedLogger limited(5s, logger, [&] { return now; });

  for (int i = 0; i < 4; ++i) limited.warn("imu.checksum", "IMU message {} failed its checksum", i);
  limited.error("ring.full", "decode ring full");
  now += 5s;
  limited.warn("imu.checksum", "IMU message {} failed its checksum", 4);
  now += 6s;
  limited.warn("imu.checksum", "IMU message {} failed its checksum", 5);
  limited.warn("imu.checksum", "IMU message {} failed its checksum", 6);
  now += 6s;
  limited.warn("imu.checksum", "IMU message {} failed its checksum", 7);

  const std::vector<std::string> lines = lines_of(out.str());
  ASSERT_EQ(lines.size(), 5U) << out.str();
  EXPECT_EQ(lines[0], "warning IMU message 0 failed its checksum");
  EXPECT_EQ(lines[1], "error decode ring full");
  EXPECT_EQ(lines[2], "warning IMU message 4 failed its checksum (3 repeats suppressed)");
  EXPECT_EQ(lines[3], "warning IMU message 5 failed its checksum");
  EXPECT_EQ(lines[4], "warning IMU message 7 failed its checksum (1 repeat suppressed)");
}

TEST(RateLimitedLogger, ALineBelowTheLevelIsNeitherPrintedNorCounted) {
  std::ostringstream out;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_st>(out);
  sink->set_pattern("%v");
  auto logger = std::make_shared<spdlog::logger>("test", sink);
  logger->set_level(spdlog::level::warn);
  Clock::time_point now{};
  RateLimitedLogger limited(5s, logger, [&] { return now; });
  limited.info("k", "hidden");
  limited.warn("k", "shown");
  EXPECT_EQ(out.str(), "shown\n");
}

}  // namespace
}  // namespace armap::daemon
