// armap-sim and armap-bundle as a user runs them: a simulated bundle validates, is the same byte
// for byte for the same seed, opens in the standard tools (capinfos, tshark, log2asc), and the
// checker catches violations planted in copies of it.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/bundle_reader.hpp"
#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;

using armap::test::CommandResult;
using armap::test::have_tool;

CommandResult run(const std::string& command, bool with_stderr = true) {
  return armap::test::run_command(command, with_stderr);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One scratch folder per test process, removed when the process ends.
fs::path work_dir() {
  static const armap::test::ScratchDir dir("armap_tools_test");
  return dir.root();
}

std::string simulate(const std::string& name, int seed, double duration_s, const std::string& extra = "--no-map") {
  const fs::path out = work_dir() / name;
  if (fs::exists(out / "manifest.json")) return out.string();
  const CommandResult r =
      run(std::string(ARMAP_SIM_EXE) + " --scene office --seed " + std::to_string(seed) + " --duration " +
          std::to_string(duration_s) + " --out " + out.string() + " --quiet " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out.string();
}

CommandResult check(const std::string& dir, const std::string& extra = "") {
  return run(std::string(ARMAP_BUNDLE_EXE) + " check " + dir + " " + extra);
}

fs::path copy_bundle(const std::string& from, const std::string& name) {
  const fs::path to = work_dir() / name;
  fs::remove_all(to);
  fs::copy(from, to, fs::copy_options::recursive);
  return to;
}

TEST(SimBundle, SimulatedOfficeValidatesWithGroundTruth) {
  const std::string dir = simulate("office_map", 2, 6.0, "--map-spacing 0.05");
  const CommandResult r = check(dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("OK: 0 errors"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("truth map"), std::string::npos) << r.output;
  for (const char* f : {armap::bundle::kGtTrajectory, armap::bundle::kGtMap, armap::bundle::kGtExtrinsics,
                        armap::bundle::kGtDynamic, armap::bundle::kCapturesJsonl, "ground_truth/visible_map.ply"}) {
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  }
}

TEST(SimBundle, SameSeedSameBytesOtherSeedOtherBytes) {
  // With a coarse map, so the ground-truth maps (map.ply, visible_map.ply) are compared too.
  const std::string a = simulate("det_a", 5, 4.0, "--map-spacing 0.1");
  const std::string b = simulate("det_b", 5, 4.0, "--map-spacing 0.1");
  const std::string c = simulate("det_c", 6, 4.0);
  for (const char* f :
       {armap::bundle::kLidarPcap, armap::bundle::kImuXbus, armap::bundle::kCanLog, armap::bundle::kCapturesJsonl,
        armap::bundle::kGtTrajectory, armap::bundle::kGtExtrinsics, armap::bundle::kGtDynamic, armap::bundle::kGtMap,
        "ground_truth/visible_map.ply"}) {
    const std::string fa = slurp(fs::path(a) / f);
    EXPECT_FALSE(fa.empty()) << f;
    EXPECT_TRUE(fa == slurp(fs::path(b) / f)) << f << " differs between two runs with seed 5";
  }
  EXPECT_FALSE(slurp(fs::path(a) / armap::bundle::kLidarPcap) == slurp(fs::path(c) / armap::bundle::kLidarPcap));
  EXPECT_FALSE(slurp(fs::path(a) / armap::bundle::kImuXbus) == slurp(fs::path(c) / armap::bundle::kImuXbus));
}

TEST(SimBundle, CapinfosAndTsharkReadThePcapAtAbout1500PacketsPerSecond) {
  if (!have_tool("capinfos") || !have_tool("tshark")) GTEST_SKIP() << "capinfos/tshark not installed (Debian tshark)";
  const std::string dir = simulate("tools", 3, 5.0);
  const std::string pcap = (fs::path(dir) / armap::bundle::kLidarPcap).string();
  const CommandResult info = run("capinfos -M -c -x -T " + pcap);
  ASSERT_EQ(info.exit_code, 0) << info.output;
  // -T: tab-separated table, second line holds the values: file, packets, rate.
  std::istringstream lines(info.output);
  std::string header, values;
  std::getline(lines, header);
  std::getline(lines, values);
  std::istringstream cols(values);
  std::string file, packets, rate;
  std::getline(cols, file, '\t');
  std::getline(cols, packets, '\t');
  std::getline(cols, rate, '\t');
  const double pps = std::stod(rate);
  EXPECT_GT(pps, 1450.0) << info.output;
  EXPECT_LT(pps, 1560.0) << info.output;
  EXPECT_GT(std::stoll(packets), 7000);
  const CommandResult ts =
      run("tshark -n -r " + pcap + " -c 20 -T fields -e ip.src -e udp.dstport -e udp.length", false);
  ASSERT_EQ(ts.exit_code, 0) << ts.output;
  EXPECT_NE(ts.output.find("192.168.1.200\t6699\t1256"), std::string::npos) << ts.output;  // 1248 + 8
  const CommandResult errs =
      run("tshark -n -r " + pcap + " -Y 'udp.length != 1256 || !udp' -T fields -e frame.number", false);
  ASSERT_EQ(errs.exit_code, 0);
  EXPECT_TRUE(errs.output.empty()) << "frames that are not 1248-byte UDP datagrams: " << errs.output;
}

TEST(SimBundle, Log2ascReadsTheCanLog) {
  if (!have_tool("log2asc")) GTEST_SKIP() << "log2asc not installed (Debian can-utils)";
  const std::string dir = simulate("tools", 3, 5.0);
  const fs::path log = fs::path(dir) / armap::bundle::kCanLog;
  const CommandResult r = run("log2asc -I " + log.string() + " can0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::size_t frames = 0, input_lines = 0;
  std::istringstream out(r.output);
  std::string line;
  const std::regex frame_line(R"(^\s*[0-9]+\.[0-9]+ 1\s+[0-9A-F]+\s+(Rx|Tx)\s+d \d)");
  while (std::getline(out, line)) frames += std::regex_search(line, frame_line) ? 1 : 0;
  std::istringstream in(slurp(log));
  while (std::getline(in, line)) ++input_lines;
  EXPECT_EQ(frames, input_lines) << r.output.substr(0, 2000);
  EXPECT_GT(frames, 500u);
}

TEST(SimBundle, CheckerCatchesPlantedViolations) {
  const std::string good = simulate("tools", 3, 5.0);
  ASSERT_EQ(check(good).exit_code, 0) << check(good).output;

  {  // a damaged MSOP magic in the middle of the capture
    const fs::path d = copy_bundle(good, "bad_magic");
    std::fstream f(d / armap::bundle::kLidarPcap, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(24 + 100 * (16 + 1290) + 16 + 42);  // record 100's payload start
    f.put('\x00');
    f.close();
    const CommandResult r = check(d.string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("magic/tail"), std::string::npos) << r.output;
  }
  {  // a cleanly closed bundle must not end mid-record
    const fs::path d = copy_bundle(good, "cut_can");
    fs::resize_file(d / armap::bundle::kCanLog, fs::file_size(d / armap::bundle::kCanLog) - 5);
    const CommandResult r = check(d.string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("can.log: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("bytes after the last complete line dropped (an incomplete line) (the manifest says"),
              std::string::npos)
        << r.output;
  }
  {  // bytes appended after the session: the manifest no longer matches
    const fs::path d = copy_bundle(good, "grown");
    std::ofstream(d / armap::bundle::kImuXbus, std::ios::app | std::ios::binary) << "\xFA\xFF\x36";
    const CommandResult r = check(d.string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("manifest.json says imu.xbus has"), std::string::npos) << r.output;
  }
  {  // the wrong rig: the datagrams match no lidar
    const fs::path d = copy_bundle(good, "other_rig");
    const char* src = std::getenv("ARMAP_SOURCE_DIR");
    std::string rig = slurp(fs::path(src ? src : ".") / "firmware_config/rig.yaml");
    rig = std::regex_replace(rig, std::regex("msop_port: 6699"), "msop_port: 6701");
    std::ofstream(d / "other_rig.yaml") << rig;
    const CommandResult r = check(d.string(), "--rig " + (d / "other_rig.yaml").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("matches no lidar of the rig"), std::string::npos) << r.output;
  }
  {  // no manifest
    const fs::path d = copy_bundle(good, "no_manifest");
    fs::remove(d / armap::bundle::kManifest);
    const CommandResult r = check(d.string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("manifest.json is missing"), std::string::npos) << r.output;
  }
}

TEST(SimBundle, ReaderMergesTheSimulatedStreamsInHostTimeOrder) {
  const std::string dir = simulate("tools", 3, 5.0);
  armap::bundle::BundleReader reader(dir);
  armap::bundle::BundleRecord r;
  armap::HostNs last = 0;
  std::uint64_t imu = 0, imu_paired = 0, lidar = 0, can = 0;
  while (reader.next(r)) {
    ASSERT_GE(r.host_ns, last);
    last = r.host_ns;
    if (r.kind == armap::bundle::StreamKind::kImu) {
      ++imu;
      imu_paired += r.imu.paired ? 1 : 0;
    }
    lidar += r.kind == armap::bundle::StreamKind::kLidar ? 1 : 0;
    can += r.kind == armap::bundle::StreamKind::kCan ? 1 : 0;
  }
  EXPECT_GT(lidar, 7000u);
  EXPECT_GT(can, 500u);
  EXPECT_GT(imu, 480u);
  EXPECT_GE(imu_paired + 2, imu);  // all but a message past the last logged pulse
}

}  // namespace
