// armap-odom's command line on the shared policy: both option spellings, the negative flags,
// usage errors with exit 2 (a zero --scan-every, a bad --lidars mask, a port out of range), a
// missing input as a failure (1), and progress on stderr in a log.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/test/file_bytes.hpp"
#include "../tool_test.hpp"

namespace armap::test {
namespace {

namespace fs = std::filesystem;

class OdomCli : public BundleSuite<4, 3> {
 protected:
  static SplitResult odom(const std::vector<std::string>& args) { return tool(ARMAP_ODOM_EXE, args); }
  static nlohmann::json summary(const std::string& out) {
    return nlohmann::json::parse(read_text((fs::path(out) / "summary.json").string()));
  }
};

TEST_F(OdomCli, OptionsInBothSpellingsReachTheRun) {
  const std::string out = dir_->path("h");
  const SplitResult r = odom({bundle_, "--out=" + out, "--lidars=horizontal", "--no-imu", "--no-scans", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json s = summary(out);
  EXPECT_EQ(s["options"]["lidar_mask"].get<std::uint32_t>(), 1u);
  EXPECT_FALSE(s["options"]["imu"].get<bool>());
  EXPECT_TRUE(s["options"]["deskew"].get<bool>());
  EXPECT_FALSE(fs::exists(fs::path(out) / "scans"));
  EXPECT_GT(s["sweeps"].get<std::uint64_t>(), 20u);

  const std::string both = dir_->path("both");
  ASSERT_EQ(odom({bundle_, "-o", both, "--lidars", "3", "--scan-every", "5", "--quiet"}).exit_code, 0);
  const nlohmann::json s2 = summary(both);
  EXPECT_EQ(s2["options"]["lidar_mask"].get<std::uint32_t>(), 3u);
  EXPECT_TRUE(s2["options"]["imu"].get<bool>());
  std::size_t scans = 0;
  for (const auto& e : fs::directory_iterator(fs::path(both) / "scans")) scans += e.path().extension() == ".pcd";
  const auto sweeps = s2["sweeps"].get<std::size_t>();
  EXPECT_EQ(scans, (sweeps + 4) / 5) << sweeps << " sweeps";
}

TEST_F(OdomCli, UsageErrorsExitTwo) {
  const std::string o = dir_->path("x");
  for (const auto& [args, reason] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--scan-every", "0"}, "--scan-every: 0 is out of range: expected 1 .. 1000000"},
           {{"--lidars", "both"}, "--lidars: expected all, horizontal or a bit mask"},
           {{"--lidars=0"}, "--lidars: expected all, horizontal or a bit mask: 0 is out of range"},
           {{"--msop-port", "65536"}, "--msop-port: 65536 is out of range: expected 1 .. 65535"},
           {{"--no-imu=maybe"}, "--no-imu"},
       }) {
    std::vector<std::string> all = {bundle_, "-o", o};
    all.insert(all.end(), args.begin(), args.end());
    const SplitResult r = odom(all);
    EXPECT_EQ(r.exit_code, 2) << reason << ": " << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(o)) << "a refused run must not create its output";
}

TEST_F(OdomCli, ProgressInALogAndAMissingInput) {
  const SplitResult r = odom({bundle_, "-o", dir_->path("log"), "--no-scans"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("armap-odom: done in "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("sweeps      "), std::string::npos) << r.out;
  const SplitResult missing = odom({dir_->path("nothing"), "-o", dir_->path("m")});
  EXPECT_EQ(missing.exit_code, 1) << missing.err;
  EXPECT_NE(missing.err.find("nothing: no such file or folder"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace armap::test
