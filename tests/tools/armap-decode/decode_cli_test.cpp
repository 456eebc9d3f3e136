// armap-decode on the command-line policy: --json (one document: rotations, totals, warnings),
// exit 1 when no point of the lidar decodes or the input is missing, exit 2 for bad arguments
// (a lidar the rig does not have among them), progress lines in a log.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/test/scratch_dir.hpp"
#include "../tool_test.hpp"

namespace armap::test {
namespace {

namespace fs = std::filesystem;

class DecodeCli : public BundleSuite<2, 8> {
 protected:
  static SplitResult decode(const std::vector<std::string>& args) { return tool(ARMAP_DECODE_EXE, args); }
};

std::size_t count_files(const fs::path& dir, const std::string& ext) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ext;
  return n;
}

TEST_F(DecodeCli, JsonListsEveryRotationWritten) {
  const std::string out = dir_->path("json");
  const SplitResult r = decode({bundle_, "--lidar=lidar_h", "--out=" + out, "--json", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tool"], "armap-decode");
  EXPECT_EQ(j["lidar"], "lidar_h");
  EXPECT_TRUE(j["ok"].get<bool>());
  const auto rotations = j["totals"]["rotations"].get<std::size_t>();
  EXPECT_GE(rotations, 15u);  // 2 s at 10 Hz, cut at the scan azimuth
  ASSERT_EQ(j["rotations"].size(), rotations);
  EXPECT_EQ(count_files(out, ".pcd"), rotations);
  EXPECT_EQ(count_files(out, ".ply"), rotations);
  std::uint64_t points = 0;
  for (const auto& rot : j["rotations"]) points += rot["points"].get<std::uint64_t>();
  EXPECT_EQ(points, j["totals"]["points"].get<std::uint64_t>());
  EXPECT_EQ(j["rotations"][1]["name"], "lidar_h_000001");
  EXPECT_TRUE(j["rotations"][1]["complete"].get<bool>());
  EXPECT_EQ(j["vertical_angles"], "DIFOP");
  EXPECT_TRUE(j["warnings"].is_array());
}

TEST_F(DecodeCli, NoPointDecodedExitsOne) {
  // A port the simulated lidar never sent to: every datagram is someone else's.
  SplitResult r = decode({bundle_, "--lidar", "lidar_h", "-o", dir_->path("none"), "--msop-port", "1234", "--quiet"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("armap-decode: no point of lidar lidar_h decoded"), std::string::npos) << r.err;
  r = decode({bundle_, "--lidar", "lidar_h", "-o", dir_->path("none_json"), "--msop-port=1234", "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_EQ(j["totals"]["points"].get<std::uint64_t>(), 0u);
  EXPECT_TRUE(j["rotations"].empty());
}

TEST_F(DecodeCli, MissingInputExitsOne) {
  const SplitResult r = decode({dir_->path("missing.pcap"), "--lidar", "lidar_h", "-o", dir_->path("m")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("missing.pcap: no such file or folder"), std::string::npos) << r.err;
}

TEST_F(DecodeCli, BadArgumentsExitTwo) {
  const std::string o = dir_->path("x");
  struct Case {
    std::vector<std::string> args;
    std::string reason;
  };
  for (const Case& c : std::vector<Case>{
           {{"--lidar", "lidar_x"}, "--lidar: no lidar 'lidar_x'"},
           {{"--lidar", "lidar_h", "--msop-port", "70000"}, "--msop-port: 70000 is out of range: expected 1 .. 65535"},
           {{"--lidar", "lidar_h", "--difop-port=0"}, "--difop-port: 0 is out of range"},
           {{"--lidar", "lidar_h", "--cut-deg", "nan"}, "--cut-deg: nan is not a finite number"},
           {{"--lidar", "lidar_h", "--cut-deg", "360"}, "--cut-deg: 360 is out of range: expected 0 <= x < 360"},
           {{"--lidar", "lidar_h", "--format", "las"}, "--format: las not in {pcd,ply,both}"},
       }) {
    std::vector<std::string> args = {bundle_, "-o", o};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const SplitResult r = decode(args);
    EXPECT_EQ(r.exit_code, 2) << c.reason << ": " << r.err;
    EXPECT_NE(r.err.find(c.reason), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

TEST_F(DecodeCli, ProgressInALogIsPlainLines) {
  const SplitResult r = decode({bundle_, "--lidar", "lidar_t", "-o", dir_->path("log")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.rfind("armap-decode: done in "), 0u) << r.err;
  EXPECT_NE(r.out.find("lidar lidar_t: "), std::string::npos) << r.out;
}

}  // namespace
}  // namespace armap::test
