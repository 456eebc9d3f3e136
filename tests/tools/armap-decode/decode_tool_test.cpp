// tools/armap-decode end to end: the real RS-16 capture as a
// bare pcap (ports by flag and by a rig file written here), a simulated bundle, a Velodyne pcap
// (refused with its reason), and argument errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <regex>

#include <unistd.h>

#include "armap/config/rig_config.hpp"
#include "armap/robosense/rs16_stream.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/ply.hpp"
#include "armap/test/scratch_dir.hpp"
#include "pcap_payloads.hpp"

namespace armap::robosense {
namespace {

namespace fs = std::filesystem;

struct ToolRun {
  int status = -1;
  std::string out;
};

ToolRun run(const std::string& args) {
  const char* bin = std::getenv("ARMAP_BINARY_DIR");
  ToolRun r;
  const std::string cmd = std::string(bin ? bin : ".") + "/tools/armap-decode " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

class ArmapDecodeTool : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* bin = std::getenv("ARMAP_BINARY_DIR");
    if (!bin || !fs::exists(std::string(bin) + "/tools/armap-decode")) GTEST_SKIP() << "armap-decode not built";
    tmp_ = scratch_.emplace("armap_decode_test").root();
    rig_ = test::source_dir() + "/firmware_config/rig.yaml";
  }

  std::size_t count(const fs::path& dir, const std::string& ext) const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ext;
    return n;
  }

  std::optional<armap::test::ScratchDir> scratch_;  // made once the tool is known to be built
  fs::path tmp_;
  std::string rig_;
};

TEST_F(ArmapDecodeTool, RealCaptureWithPortOverride) {
  const std::string pcap = test::shared_data("rs16-washing-house/rs16_washing_house.pcap");
  if (pcap.empty()) GTEST_SKIP() << "real capture not found under ARMAP_SHARED_DATA";
  const fs::path out = tmp_ / "real";
  const ToolRun r = run(pcap + " --lidar lidar_h --rig " + rig_ + " --msop-port 2244 -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("41 rotations (39 complete, 2 partial), 1056856 points"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("MSOP accepted 3000, rejected 0, lost (counter gaps) 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("clock: not synced"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warning: lidar clock not synced"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lidar_h_000000  2017-01-01T00:03:19."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PARTIAL (started mid-rotation)"), std::string::npos) << r.out;
  EXPECT_EQ(count(out, ".pcd"), 41u);
  EXPECT_EQ(count(out, ".ply"), 41u);

  // Rotation 5 from the files equals the library's rotation 5, field by field.
  config::LidarConfig lidar = config::load_rig_config(rig_).lidars.at(0);
  lidar.msop_port = 2244;
  Rs16Stream stream(lidar, 0);
  std::vector<Scan> scans;
  Scan s;
  for (const auto& d : test::read_udp_payloads(pcap)) {
    if (d.dst_port == 2244) stream.on_msop(d.payload);
    if (d.dst_port == 7788) stream.on_difop(d.payload);
    while (stream.take_scan(s)) scans.push_back(s);
  }
  ASSERT_GT(scans.size(), 5u);
  const Scan& want = scans[5];
  for (const std::string ext : {".pcd", ".ply"}) {
    const io::PointCloud got = ext == ".pcd" ? io::read_pcd((out / ("lidar_h_000005" + ext)).string())
                                             : io::read_ply((out / ("lidar_h_000005" + ext)).string());
    ASSERT_EQ(got.size(), want.points.size()) << ext;
    ASSERT_EQ(got.ring.size(), got.size()) << ext;
    ASSERT_EQ(got.intensity.size(), got.size()) << ext;
    ASSERT_EQ(got.time_s.size(), got.size()) << ext;
    ASSERT_EQ(got.stamp_tst_us, want.stamp_tst_us) << ext;
    for (std::size_t i = 0; i < got.size(); ++i) {
      const LidarPoint& p = want.points[i];
      ASSERT_EQ(got.points[i].x(), p.x);
      ASSERT_EQ(got.points[i].y(), p.y);
      ASSERT_EQ(got.points[i].z(), p.z);
      ASSERT_EQ(got.intensity[i], p.intensity);
      ASSERT_EQ(got.ring[i], p.ring);
      // t = float32 seconds from the stamp (docs/file-formats.md).
      ASSERT_EQ(got.time_s[i], static_cast<double>(static_cast<float>(static_cast<double>(p.dt_ns) * 1e-9)));
    }
  }
}

TEST_F(ArmapDecodeTool, RealCaptureWithARigFile) {
  const std::string pcap = test::shared_data("rs16-washing-house/rs16_washing_house.pcap");
  if (pcap.empty()) GTEST_SKIP() << "real capture not found under ARMAP_SHARED_DATA";
  config::RigConfig rig = config::load_rig_config(rig_);
  rig.lidars.at(1).msop_port = 2244;  // the unit as lidar_t, cut where rslidar_sdk cut it
  rig.lidars.at(1).difop_port = 7788;
  rig.lidars.at(0).difop_port = 7790;
  rig.lidars.at(1).scan_cut_azimuth_rad = 8.5 * std::numbers::pi / 180.0;
  const fs::path rig_file = tmp_ / "washing_house_rig.yaml";
  std::ofstream(rig_file) << config::emit_rig_yaml(rig);
  const ToolRun r = run(pcap + " --lidar lidar_t --rig " + rig_file.string() + " -o " + (tmp_ / "t").string() +
                        " --format pcd --quiet");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("40 rotations (40 complete, 0 partial)"), std::string::npos) << r.out;
  EXPECT_EQ(count(tmp_ / "t", ".pcd"), 40u);
  EXPECT_EQ(count(tmp_ / "t", ".ply"), 0u);
  const io::PointCloud c = io::read_pcd((tmp_ / "t" / "lidar_t_000000.pcd").string());
  EXPECT_GT(c.size(), 20000u);
}

TEST_F(ArmapDecodeTool, SimulatedBundle) {
  const char* bin = std::getenv("ARMAP_BINARY_DIR");
  const std::string sim = std::string(bin) + "/tools/armap-sim";
  if (!fs::exists(sim)) GTEST_SKIP() << "armap-sim not built";
  const fs::path bundle = tmp_ / "bundle";
  ASSERT_EQ(std::system((sim + " --scene office --seed 2 --duration 1.5 --no-map --quiet --out " + bundle.string() +
                         " > /dev/null")
                            .c_str()),
            0);
  const ToolRun r = run(bundle.string() + " --lidar lidar_t -o " + (tmp_ / "sim").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("clock: synced"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vertical angles: DIFOP"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lost (counter gaps) 0"), std::string::npos) << r.out;
  const std::regex rot(R"((\d+) rotations \((\d+) complete)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, rot)) << r.out;
  EXPECT_GE(std::stoi(m[2]), 13);  // 1.5 s at 10 Hz, minus the partial ends
  EXPECT_EQ(count(tmp_ / "sim", ".pcd"), static_cast<std::size_t>(std::stoi(m[1])));
  const io::PointCloud c = io::read_ply((tmp_ / "sim" / "lidar_t_000001.ply").string());
  ASSERT_GT(c.size(), 10000u);
  ASSERT_TRUE(c.stamp_tst_us.has_value());
  EXPECT_GT(*c.stamp_tst_us, 1'700'000'000'000'000);  // TST of 2026
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_GE(c.time_s[i], -0.11);  // seconds from the rotation's stamp
    ASSERT_LE(c.time_s[i], 0.11);
    ASSERT_LT(c.ring[i], 16);
  }
}

TEST_F(ArmapDecodeTool, VelodyneCaptureIsRefusedWithItsReason) {
  const std::string pcap = test::shared_data("velodyne-rust-lidar-utils/velodyne_example.pcap");
  if (pcap.empty()) GTEST_SKIP() << "Velodyne capture not found under ARMAP_SHARED_DATA";
  const ToolRun r = run(pcap + " --lidar lidar_h --rig " + rig_ + " --msop-port 2368 -o " + (tmp_ / "v").string());
  EXPECT_EQ(r.status, 1) << r.out;  // bad input data
  EXPECT_NE(r.out.find("1206-byte payload: a Velodyne VLP-16 packet, not RS-16 MSOP (1248 bytes)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("armap-decode: no point of lidar lidar_h decoded"), std::string::npos) << r.out;
}

TEST_F(ArmapDecodeTool, ArgumentErrors) {
  const std::string pcap = test::shared_data("rs16-washing-house/rs16_washing_house.pcap");
  const std::string input = pcap.empty() ? rig_ : pcap;
  // Usage errors exit 2 (tools/common exit_code.hpp); a missing input is a failure, 1.
  ToolRun r = run(input + " --lidar lidar_x --rig " + rig_ + " -o " + (tmp_ / "x").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("no lidar 'lidar_x'"), std::string::npos) << r.out;
  r = run(input + " --lidar lidar_h --rig " + rig_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--out is required"), std::string::npos) << r.out;
  r = run((tmp_ / "missing.pcap").string() + " --lidar lidar_h -o " + (tmp_ / "x").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("no such file"), std::string::npos) << r.out;
  r = run(input + " --lidar lidar_h --rig " + rig_ + " -o " + (tmp_ / "x").string() + " --msop-port 70000");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--msop-port"), std::string::npos) << r.out;
  r = run(input + " --lidar lidar_h --bogus -o " + (tmp_ / "x").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("unexpected argument: --bogus"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace armap::robosense
