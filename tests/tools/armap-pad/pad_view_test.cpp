// armap-pad's views without DDS: the coverage sketch's geometry, the state as JSON and as a log
// line, the screen with and without guidance.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "armap/daemon/dds/fields.hpp"
#include "coverage_sketch.hpp"
#include "state_json.hpp"
#include "watch_view.hpp"

namespace armap::tools::pad {
namespace {

namespace dds = daemon::dds;

// Where a character is: (row, col), or (-1, -1).
std::pair<int, int> find(const std::vector<std::string>& lines, char c) {
  for (std::size_t r = 0; r < lines.size(); ++r) {
    const std::size_t col = lines[r].find(c);
    if (col != std::string::npos) return {static_cast<int>(r), static_cast<int>(col)};
  }
  return {-1, -1};
}

TEST(CoverageSketch, TopViewHasXRightYUpAndTheLatestPosition) {
  CoverageSketch sketch;
  // A wall along x at y = 10 and the walker below it moving right, ending at (9, 0).
  std::vector<float> wall;
  for (int i = 0; i <= 40; ++i) wall.insert(wall.end(), {static_cast<float>(i) * 0.25F, 10.0F, 1.0F});
  sketch.add_points(wall);
  for (int x = 0; x <= 9; ++x) sketch.add_position(x, 0.0);
  const std::vector<std::string> lines = sketch.render(60, 24);
  ASSERT_EQ(lines.size(), 24U);
  for (const std::string& l : lines) EXPECT_EQ(l.size(), 60U);
  const auto wall_at = find(lines, '#');
  const auto here = find(lines, '@');
  const auto walked = find(lines, '.');
  ASSERT_GE(wall_at.first, 0);
  ASSERT_GE(here.first, 0);
  ASSERT_GE(walked.first, 0);
  EXPECT_LT(wall_at.first, here.first) << "y up: the wall at y=10 is drawn above the walk at y=0";
  EXPECT_GT(here.second, walked.second) << "x right: the walk ends at its right";
  EXPECT_EQ(sketch.cells(), 41U);
}

TEST(CoverageSketch, OneScaleForBothAxesWithCharactersTwiceAsTallAsWide) {
  CoverageSketch sketch;
  // A square of 10 m: as wide on screen as tall, i.e. twice as many columns as rows.
  const std::vector<float> corners = {0, 0, 0, 10, 0, 0, 0, 10, 0, 10, 10, 0};
  sketch.add_points(corners);
  const std::vector<std::string> lines = sketch.render(60, 24);
  int min_r = 99, max_r = -1, min_c = 99, max_c = -1;
  for (int r = 0; r < 24; ++r) {
    for (int c = 0; c < 60; ++c) {
      if (lines[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] != '#') continue;
      min_r = std::min(min_r, r);
      max_r = std::max(max_r, r);
      min_c = std::min(min_c, c);
      max_c = std::max(max_c, c);
    }
  }
  EXPECT_EQ(max_r - min_r, 23) << "the square's height fills the rows";
  EXPECT_NEAR(max_c - min_c, 2 * (max_r - min_r), 2);
}

TEST(CoverageSketch, NothingSeenIsBlankAndBrokenPointsAreIgnored) {
  CoverageSketch sketch;
  EXPECT_EQ(sketch.render(10, 3), std::vector<std::string>(3, std::string(10, ' ')));
  const std::vector<float> broken = {std::nanf(""), 1, 0, 1e30F, 1, 0, 1, 1};  // the last triplet is cut
  sketch.add_points(broken);
  EXPECT_EQ(sketch.cells(), 0U);
}

dds::Sample<armap_msg_DaemonState> sample_state() {
  dds::Sample<armap_msg_DaemonState> s;
  dds::set_string(s->rig_name, "backpack-01", "rig");
  s->seq = 7;
  s->host_time_ns = 10'000'000'000;
  s->session = armap_msg_SESSION_RECORDING;
  dds::set_string(s->bundle_path, "/data/b1", "path");
  s->recording_bytes = 3 << 20;
  const auto lidars = dds::resize_sequence(s->lidars, 1, armap_msg_kMaxLidars);
  dds::set_string(lidars[0].id, "lidar_t", "id");
  lidars[0].packets_per_s = 750.0F;
  lidars[0].sync = armap_msg_LIDAR_UNSYNCED;
  lidars[0].drops.kernel = 3;
  const auto guidance = dds::resize_sequence(s->guidance, 1, armap_msg_kMaxGuidance);
  guidance[0].flag = armap_msg_GUIDANCE_LIDAR_UNSYNCED;
  dds::set_text(guidance[0].reason, "lidar_t lost its PPS lock");
  guidance[0].since_host_ns = 4'000'000'000;
  return s;
}

TEST(PadView, StateJsonNamesEveryFieldAndEnumerator) {
  const nlohmann::json j = state_json(*sample_state());
  EXPECT_EQ(j["rig_name"], "backpack-01");
  EXPECT_EQ(j["session"], "RECORDING");
  EXPECT_EQ(j["bundle_path"], "/data/b1");
  EXPECT_EQ(j["lidars"][0]["sync"], "UNSYNCED");
  EXPECT_EQ(j["lidars"][0]["drops"]["kernel"], 3);
  EXPECT_EQ(j["guidance"][0]["flag"], "LIDAR_UNSYNCED");
  EXPECT_EQ(j["guidance"][0]["reason"], "lidar_t lost its PPS lock");
  for (const char* key : {"imu", "time_sync", "camera", "odometry", "recorder", "disk_free_bytes"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

TEST(PadView, TheLogLineAndTheScreenCarryTheGuidance) {
  WatchModel m;
  m.state = sample_state();
  EXPECT_EQ(state_line(**m.state),
            "seq=7 rig=backpack-01 session=RECORDING bytes=3145728 lidar_t=750pkt/s,UNSYNCED imu=CONFIGURING "
            "guidance=LIDAR_UNSYNCED");
  const std::string coloured = render_screen(m, "backpack-01", 0, ScreenStyle{});
  EXPECT_NE(coloured.find("\x1b[1;31m! LIDAR_UNSYNCED\x1b[0m  lidar_t lost its PPS lock (for 6 s)"), std::string::npos)
      << coloured;
  const std::string plain = render_screen(m, "backpack-01", 0, ScreenStyle{false, 20, 5});
  EXPECT_EQ(plain.find("\x1b["), std::string::npos);
  EXPECT_NE(plain.find("3.0 MiB recorded"), std::string::npos) << plain;
  EXPECT_NE(plain.find("pose      none yet"), std::string::npos) << plain;
  m.state_age_s = 5.0;
  EXPECT_NE(render_screen(m, "x", 0, ScreenStyle{false, 20, 5}).find("no news"), std::string::npos);

  WatchModel waiting;
  EXPECT_NE(render_screen(waiting, "(any)", 4, ScreenStyle{}).find("waiting for the daemon's state"),
            std::string::npos);
  dds::resize_sequence(m.state->get().guidance, 0, armap_msg_kMaxGuidance);
  EXPECT_NE(render_screen(m, "x", 0, ScreenStyle{}).find("guidance  none: all is well"), std::string::npos);
}

TEST(PadView, BytesReadAsAnOperatorReadsThem) {
  EXPECT_EQ(human_bytes(512), "512 B");
  EXPECT_EQ(human_bytes(1536), "1.5 KiB");
  EXPECT_EQ(human_bytes(200ULL << 30U), "200.0 GiB");
}

}  // namespace
}  // namespace armap::tools::pad
