// BundleSensorReader (the odometry's input) on simulated bundles with what a power cut and the
// network leave: zero-filled and garbage tails, a foreign manifest with --rig, a capture status
// it does not know, and MSOP datagrams out of order. It reads through, says what it dropped and
// tolerated, and hands the reorder counters on.
#include "armap/config/shipped_files.hpp"
#include "armap/bundle_input/bundle_sensor_reader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/bundle/manifest.hpp"
#include "armap/io/byte_order.hpp"
#include "armap/sim/scan/scan_simulation.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"
#include "armap/test/sim_bundle.hpp"

namespace armap::bundle_input {
namespace {

namespace fs = std::filesystem;

const armap::test::ScratchDir& scratch() {
  static const armap::test::ScratchDir dir("armap_input_hostile");
  return dir;
}

const std::string& clean() {
  static const std::string dir = armap::test::simulate_office(scratch().path("clean"), 7, 10.0);
  return dir;
}

fs::path copy(const std::string& name) { return armap::test::copy_bundle(clean(), scratch().root() / name); }

using armap::test::append_bytes;

struct Read {
  std::uint64_t scans = 0, imu = 0, captures = 0;
  std::vector<CaptureStatus> statuses;
  BundleInputStats stats;
  std::vector<std::string> dropped, warnings;
};

Read read(const fs::path& dir, const BundleInputOptions& options = {}) {
  BundleSensorReader reader(dir.string(), options);
  SensorEvent e;
  Read r;
  while (reader.next(e)) {
    r.scans += e.kind == SensorEvent::Kind::kScan;
    r.imu += e.kind == SensorEvent::Kind::kImu;
    if (e.kind == SensorEvent::Kind::kCapture) {
      ++r.captures;
      r.statuses.push_back(e.capture.status);
    }
  }
  r.stats = reader.stats();
  r.dropped = reader.dropped_tails();
  r.warnings = reader.warnings();
  return r;
}

TEST(HostileBundleInput, TailsOnEveryStreamAreDroppedAndSaid) {
  const Read base = read(clean());
  ASSERT_GT(base.scans, 150u);
  ASSERT_GT(base.imu, 900u);
  EXPECT_TRUE(base.dropped.empty());
  const fs::path dir = copy("tails");
  append_bytes(dir / bundle::kCanLog, std::vector<std::uint8_t>(65536, 0));
  append_bytes(dir / bundle::kImuXbus, std::vector<std::uint8_t>(4096, 0));
  std::vector<std::uint8_t> junk(2000);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<std::uint8_t>(i * 7919 % 251 + 3);
  append_bytes(dir / bundle::kLidarPcap, junk);
  const Read got = read(dir);
  EXPECT_EQ(got.scans, base.scans);
  EXPECT_EQ(got.imu, base.imu);
  EXPECT_EQ(got.captures, base.captures);
  EXPECT_EQ(got.dropped, (std::vector<std::string>{
                             "lidar.pcap: 2,000 bytes after the last complete record dropped (garbage)",
                             "can.log: 65,536 bytes after the last complete line dropped (zero-filled)",
                             "imu.xbus: 4,096 bytes after the last complete message dropped (zero-filled)"}));
}

TEST(HostileBundleInput, ForeignManifestWithRigIsAWarning) {
  const fs::path dir = copy("foreign");
  std::string text = armap::test::read_text((dir / bundle::kManifest).string());
  text.replace(text.find("\"format_version\": 1"), 19, "\"format_version\": \"2.1\"");
  armap::test::write_text((dir / bundle::kManifest).string(), text);
  EXPECT_THROW(read(dir), std::runtime_error);
  BundleInputOptions o;
  o.rig_path = config::default_rig_path();
  const Read got = read(dir, o);
  EXPECT_EQ(got.scans, read(clean()).scans);
  ASSERT_EQ(got.warnings.size(), 1u);
  EXPECT_NE(got.warnings[0].find("format_version: expected an integer"), std::string::npos) << got.warnings[0];
}

TEST(HostileBundleInput, UnknownCaptureStatusIsACaptureWithoutImages) {
  const fs::path dir = copy("status");
  std::string log = armap::test::read_text((dir / bundle::kCapturesJsonl).string());
  const auto at = log.find("\"no_images\"");
  ASSERT_NE(at, std::string::npos);
  log.replace(at, 11, "\"smudged\"");
  armap::test::write_text((dir / bundle::kCapturesJsonl).string(), log);
  const Read got = read(dir);
  EXPECT_EQ(got.scans, read(clean()).scans);
  ASSERT_FALSE(got.statuses.empty());
  EXPECT_EQ(got.statuses[0], CaptureStatus::kUnknown);
  ASSERT_EQ(got.warnings.size(), 1u);
  EXPECT_NE(got.warnings[0].find("status \"smudged\""), std::string::npos) << got.warnings[0];
}

TEST(HostileBundleInput, ReorderCountersReachTheStats) {
  const fs::path dir = copy("reorder");
  auto bytes = armap::test::read_file((dir / bundle::kLidarPcap).string());
  std::vector<std::size_t> msop;  // record offsets of lidar_h MSOP (UDP port 6699)
  for (std::size_t at = 24; at + 16 <= bytes.size(); at += 16 + io::load_le32(bytes.data() + at + 8)) {
    if (io::load_be16(bytes.data() + at + 16 + 36) == 6699) msop.push_back(at);
  }
  ASSERT_GT(msop.size(), 1000u);
  const std::size_t a = msop[700], b = msop[701];
  // Exchange the two datagrams but keep the capture times (they arrived in the other order).
  std::vector<std::uint8_t> first(bytes.begin() + static_cast<std::ptrdiff_t>(a + 16),
                                  bytes.begin() + static_cast<std::ptrdiff_t>(a + 16 + 1290));
  std::copy_n(bytes.begin() + static_cast<std::ptrdiff_t>(b + 16), 1290, bytes.begin() + static_cast<std::ptrdiff_t>(a + 16));
  std::copy(first.begin(), first.end(), bytes.begin() + static_cast<std::ptrdiff_t>(b + 16));
  armap::test::write_file((dir / bundle::kLidarPcap).string(), bytes);
  const Read base = read(clean());
  const Read got = read(dir);
  EXPECT_EQ(got.scans, base.scans);
  EXPECT_EQ(got.stats.lidars.at(0).reordered_packets, 1u);
  EXPECT_EQ(got.stats.lidars.at(0).lost_packets, 0u);
  EXPECT_EQ(got.stats.lidars.at(0).scans_complete, base.stats.lidars.at(0).scans_complete);
}

}  // namespace
}  // namespace armap::bundle_input
