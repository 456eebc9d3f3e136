// The progress reporter on a virtual clock: plain lines every 10 s into a log, a bar redrawn in
// place on a terminal, nothing with --quiet, a finished line either way.
#include "armap/tools/progress.hpp"

#include <algorithm>
#include <cstdio>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace armap::tools {
namespace {

// What a reporter wrote, through a real FILE (tmpfile), as the tools write to stderr.
class Capture {
 public:
  Capture() : file_(std::tmpfile()) {}
  ~Capture() { std::fclose(file_); }
  std::FILE* file() { return file_; }
  std::string text() {
    std::fflush(file_);
    std::rewind(file_);
    std::string s;
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, file_)) > 0) s.append(buf, n);
    return s;
  }

 private:
  std::FILE* file_;
};

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

ProgressStyle log_style() {
  ProgressStyle s;
  s.terminal = false;
  return s;
}

ProgressStyle terminal_style() {
  ProgressStyle s;
  s.terminal = true;
  s.width = 100;
  return s;
}

TEST(Progress, LogGetsALineEveryTenSecondsAndOneAtTheEnd) {
  Capture out;
  double now = 0.0;
  {
    ProgressReporter p("armap-x", log_style(), out.file(), [&] { return now; });
    // 35 s of work at 2 units/s, updated 10 times a second: lines at 10, 20 and 30 s.
    for (int k = 1; k <= 350; ++k) {
      now = 0.1 * k;
      p.update(now / 35.0, "work", 2.0 * now, "units");
    }
    p.finish();
  }
  const std::string text = out.text();
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
  EXPECT_EQ(text.find('\x1b'), std::string::npos) << text;
  const auto l = lines(text);
  ASSERT_EQ(l.size(), 4u) << text;
  EXPECT_EQ(l[0], "armap-x:  28 %  work  2.0 units/s  elapsed 0:10  ETA 0:25");
  EXPECT_EQ(l[1], "armap-x:  57 %  work  2.0 units/s  elapsed 0:20  ETA 0:15");
  EXPECT_EQ(l[2], "armap-x:  85 %  work  2.0 units/s  elapsed 0:30  ETA 0:05");
  EXPECT_EQ(l[3], "armap-x: done in 0:35");
}

TEST(Progress, RateIsPerStageAndDetailEndsTheLine) {
  Capture out;
  double now = 0.0;
  ProgressReporter p("armap-x", log_style(), out.file(), [&] { return now; });
  now = 4.0;
  p.update(0.2, "setup", 1, "scene");
  now = 5.0;
  p.update(0.25, "lidars", 0, "sim-s");  // a new stage starts its own rate clock
  now = 15.0;
  p.update(0.5, "lidars", 30, "sim-s", "41 tracking, 0 lost");
  const auto l = lines(out.text());
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0], "armap-x:  50 %  lidars  3.0 sim-s/s  elapsed 0:15  ETA 0:15  41 tracking, 0 lost");
}

TEST(Progress, TerminalRedrawsABarInPlaceAndEndsItsLine) {
  Capture out;
  double now = 0.0;
  {
    ProgressReporter p("armap-x", terminal_style(), out.file(), [&] { return now; });
    for (int k = 1; k <= 20; ++k) {
      now = 0.5 * k;
      p.update(k / 20.0, "map", 1e5 * k, "samples");
    }
    p.finish();
  }
  const std::string text = out.text();
  // Every redraw starts at column 0 and erases what a longer line left; one newline, at the end.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\r'), 21) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.find("\x1b[K"), std::string::npos);
  // Half way: half the bar, the percentage, the stage's rate and the whole run's ETA.
  const std::regex half(R"(armap-x \[#{1,40}\.{1,40}\]  50 %  map  222 k samples/s  ETA 0:05)");
  EXPECT_TRUE(std::regex_search(text, half)) << text;
  const std::regex full(R"(\rarmap-x \[#+\] 100 %  done.*ETA 0:00\x1b\[K\n$)");
  EXPECT_TRUE(std::regex_search(text, full)) << text;
}

TEST(Progress, TerminalLinesFitTheWidth) {
  Capture out;
  double now = 0.0;
  ProgressStyle narrow = terminal_style();
  narrow.width = 50;
  ProgressReporter p("armap-x", narrow, out.file(), [&] { return now; });
  now = 1.0;
  p.update(0.5, "a stage with a long name", 10, "units", "and a long detail that cannot fit");
  const std::string text = out.text();
  ASSERT_GT(text.size(), 4u);
  const std::string frame = text.substr(1, text.size() - 1 - 3);  // between \r and \x1b[K
  EXPECT_LE(frame.size(), 49u) << frame;
}

TEST(Progress, QuietPrintsNothing) {
  Capture out;
  double now = 0.0;
  {
    ProgressStyle quiet = terminal_style();
    quiet.enabled = false;
    ProgressReporter p("armap-x", quiet, out.file(), [&] { return now; });
    for (int k = 1; k <= 100; ++k) {
      now = k;
      p.update(k / 100.0, "work", k, "units");
    }
    p.finish();
  }
  EXPECT_EQ(out.text(), "");
}

TEST(Progress, AnUnfinishedBarIsEndedSoAnErrorStartsOnItsOwnLine) {
  Capture out;
  double now = 0.0;
  {
    ProgressReporter p("armap-x", terminal_style(), out.file(), [&] { return now; });
    now = 1.0;
    p.update(0.3, "work", 3, "units");
  }  // as when an exception unwinds the tool's body
  const std::string text = out.text();
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.find(" 30 %"), std::string::npos) << text;
}

TEST(Progress, DurationsReadAsClocks) {
  EXPECT_EQ(ProgressReporter::format_duration(0), "0:00");
  EXPECT_EQ(ProgressReporter::format_duration(59.4), "0:59");
  EXPECT_EQ(ProgressReporter::format_duration(61), "1:01");
  EXPECT_EQ(ProgressReporter::format_duration(3723), "1:02:03");
  EXPECT_EQ(ProgressReporter::format_duration(-5), "0:00");
}

}  // namespace
}  // namespace armap::tools
