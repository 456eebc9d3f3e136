// What armap_daemon_runtime's logging writes to stderr: run daemon_logging_demo in a child as
// systemd would (JOURNAL_STREAM or INVOCATION_ID set: sd-daemon priority prefixes, no time),
// into a file (plain lines with date and time) and on a pseudo-terminal (colour), and check the
// lines themselves. Plus the pure pieces: the style rule, the level words, the priorities.
#include "armap/daemon/logging.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "armap/test/pty_command.hpp"
#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::daemon {
namespace {

const std::string kDemo = ARMAP_LOGGING_DEMO;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The demo's stderr, with the environment the prefix sets (after clearing systemd's variables,
// which a CI runner under systemd may have).
std::vector<std::string> demo_stderr(const std::string& env, const std::string& args = "") {
  const test::ScratchDir scratch("armap-logging-test");
  const test::SplitResult r =
      test::run_command_split("env -u JOURNAL_STREAM -u INVOCATION_ID " + env + " " + kDemo + " " + args, scratch.root().string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");  // logs go to stderr only
  return lines_of(r.err);
}

TEST(Logging, UnderTheJournalLinesCarryTheSdDaemonPriorityAndNothingElse) {
  const std::vector<std::string> lines = demo_stderr("JOURNAL_STREAM=8:123456", "--log-level debug");
  const std::vector<std::string> expected{"<7>demo debug", "<6>demo info", "<4>demo warning", "<3>demo error",
                                          "<4>demo repeat 0"};
  EXPECT_EQ(lines, expected);
}

TEST(Logging, InvocationIdAloneAlsoMeansSystemd) {
  const std::vector<std::string> lines = demo_stderr("INVOCATION_ID=0123456789abcdef");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "<6>demo info");  // default level info: no debug line
}

TEST(Logging, IntoAFileLinesArePlainWithDateTimeProgramAndLevel) {
  const std::vector<std::string> lines = demo_stderr("");
  ASSERT_EQ(lines.size(), 4U);
  const std::regex plain(R"(\d{4}-\d{2}-\d{2} \d{2}:\d{2}:\d{2}\.\d{3} logging_demo (info|warning|error): demo .*)");
  for (const std::string& line : lines) EXPECT_TRUE(std::regex_match(line, plain)) << line;
  EXPECT_NE(lines[0].find("info: demo info"), std::string::npos);
  EXPECT_NE(lines[1].find("warning: demo warning"), std::string::npos);
  EXPECT_NE(lines[3].find("warning: demo repeat 0"), std::string::npos);
}

TEST(Logging, TheLevelOptionDropsLinesBelowIt) {
  const std::vector<std::string> lines = demo_stderr("JOURNAL_STREAM=8:123456", "--log-level error");
  const std::vector<std::string> expected{"<3>demo error"};
  EXPECT_EQ(lines, expected);
}

TEST(Logging, OnATerminalLinesAreColouredWithTheTime) {
  const test::PtyResult r = test::run_on_pty({"/usr/bin/env", "-u", "JOURNAL_STREAM", "-u", "INVOCATION_ID", kDemo});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\x1b["), std::string::npos) << r.output;  // an ANSI colour sequence
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\d{2}:\d{2}:\d{2}\.\d{3} logging_demo )"))) << r.output;
  EXPECT_NE(r.output.find("demo warning"), std::string::npos);
  EXPECT_EQ(r.output.find("<4>"), std::string::npos);
}

TEST(Logging, ABadLevelWordIsAUsageError) {
  const test::ScratchDir scratch("armap-logging-test");
  const test::SplitResult r = test::run_command_split(kDemo + " --log-level loud", scratch.root().string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("trace, debug, info, warning, error, critical, off"), std::string::npos) << r.err;
}

TEST(LogStyle, SystemdWinsThenTheTerminal) {
  EXPECT_EQ(choose_log_style(true, true), LogStyle::kJournal);
  EXPECT_EQ(choose_log_style(true, false), LogStyle::kJournal);
  EXPECT_EQ(choose_log_style(false, true), LogStyle::kTerminal);
  EXPECT_EQ(choose_log_style(false, false), LogStyle::kPlain);
}

TEST(LogLevel, ParsesTheWordsAndRefusesOthers) {
  EXPECT_EQ(parse_log_level("debug"), spdlog::level::debug);
  EXPECT_EQ(parse_log_level("warning"), spdlog::level::warn);
  EXPECT_EQ(parse_log_level("warn"), spdlog::level::warn);
  EXPECT_EQ(parse_log_level("err"), spdlog::level::err);
  EXPECT_EQ(parse_log_level("off"), spdlog::level::off);
  EXPECT_EQ(parse_log_level("Info"), std::nullopt);
  EXPECT_EQ(parse_log_level("verbose"), std::nullopt);
  EXPECT_EQ(parse_log_level(""), std::nullopt);
}

TEST(LogLevel, MapsToTheSdDaemonPriorities) {
  EXPECT_EQ(sd_priority(spdlog::level::critical), 2);
  EXPECT_EQ(sd_priority(spdlog::level::err), 3);
  EXPECT_EQ(sd_priority(spdlog::level::warn), 4);
  EXPECT_EQ(sd_priority(spdlog::level::info), 6);
  EXPECT_EQ(sd_priority(spdlog::level::debug), 7);
  EXPECT_EQ(sd_priority(spdlog::level::trace), 7);
}

}  // namespace
}  // namespace armap::daemon
