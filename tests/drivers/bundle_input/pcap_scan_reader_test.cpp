// PcapScanReader against BundleSensorReader on a simulated bundle's lidar.pcap (same scans, bit for
// bit, from the same packets), on hostile input, and on the real RS-16 capture of
// ARMAP_SHARED_DATA/rs16-washing-house (skipped when that folder is absent).
#include "armap/bundle_input/pcap_scan_reader.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "armap/bundle/bundle_layout.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/config/shipped_files.hpp"
#include "armap/io/pcap_writer.hpp"
#include "armap/sim/scan/scan_simulation.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::bundle_input {
namespace {

namespace fs = std::filesystem;

config::RigConfig default_rig() { return config::load_rig_config(config::default_rig_path()); }

std::string washing_house_pcap() {
  const char* root = std::getenv("ARMAP_SHARED_DATA");
  if (root == nullptr) return {};
  const fs::path p = fs::path(root) / "rs16-washing-house" / "rs16_washing_house.pcap";
  return fs::is_regular_file(p) ? p.string() : std::string();
}

std::vector<SensorEvent> read_scans(PcapScanReader& reader) {
  std::vector<SensorEvent> out;
  SensorEvent e;
  double last_progress = 0;
  while (reader.next(e)) {
    EXPECT_EQ(e.kind, SensorEvent::Kind::kScan);
    EXPECT_GE(reader.progress(), last_progress);
    last_progress = reader.progress();
    out.push_back(e);
  }
  EXPECT_EQ(reader.progress(), 1.0);
  return out;
}

TEST(PcapScanReader, SimulatedBundlePcapGivesTheBundleReadersScans) {
  test::ScratchDir dir("pcap-scan-reader");
  sim::ScanSimulationOptions o;
  o.scene = "office";
  o.seed = 7;
  o.duration_s = 2.0;
  o.out_dir = dir.path("bundle");
  o.write_map = false;
  sim::run_scan_simulation(o);

  // The bundle reader's scans per lidar: the reference.
  std::vector<std::vector<Scan>> expected(2);
  {
    BundleSensorReader bundle(o.out_dir);
    SensorEvent e;
    while (bundle.next(e)) {
      if (e.kind == SensorEvent::Kind::kScan) expected.at(e.scan.lidar_id).push_back(e.scan);
    }
  }
  const config::RigConfig rig = default_rig();
  for (int lidar = 0; lidar < 2; ++lidar) {
    SCOPED_TRACE(lidar);
    PcapScanOptions opt;
    opt.lidar_index = lidar;
    PcapScanReader reader(o.out_dir + "/" + bundle::kLidarPcap, rig, opt);
    const std::vector<SensorEvent> got = read_scans(reader);
    const auto& want = expected[static_cast<std::size_t>(lidar)];
    ASSERT_GE(want.size(), 15u);  // 2 s at 10 Hz, first and last partial
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      const Scan& g = got[i].scan;
      const Scan& w = want[i];
      EXPECT_EQ(g.lidar_id, lidar);
      EXPECT_EQ(g.stamp_tst_us, w.stamp_tst_us);
      EXPECT_EQ(g.packets, w.packets);
      EXPECT_EQ(g.complete, w.complete);
      ASSERT_EQ(g.points.size(), w.points.size());
      for (std::size_t k = 0; k < g.points.size(); ++k) {
        ASSERT_EQ(g.points[k].x, w.points[k].x);
        ASSERT_EQ(g.points[k].dt_ns, w.points[k].dt_ns);
        ASSERT_EQ(g.points[k].ring, w.points[k].ring);
      }
    }
    // The other lidar's datagrams are counted, not decoded.
    EXPECT_GT(reader.stats().other_datagrams, 0u);
    EXPECT_EQ(reader.stats().not_udp, 0u);
    EXPECT_EQ(reader.stats().lidar.lost_packets, 0u);
  }
}

TEST(PcapScanReader, RefusesBadOptionsAndMissingFiles) {
  const config::RigConfig rig = default_rig();
  test::ScratchDir dir("pcap-scan-reader");
  const std::string empty = dir.path("empty.pcap");
  io::PcapWriter(empty).close();
  PcapScanOptions o;
  o.lidar_index = 2;
  EXPECT_THROW(PcapScanReader(empty, rig, o), std::invalid_argument);
  o.lidar_index = -1;
  EXPECT_THROW(PcapScanReader(empty, rig, o), std::invalid_argument);
  o = {};
  o.overrides.msop_port = 0;
  EXPECT_THROW(PcapScanReader(empty, rig, o), std::invalid_argument);
  o.overrides.msop_port = 70000;
  EXPECT_THROW(PcapScanReader(empty, rig, o), std::invalid_argument);
  o = {};
  o.overrides.msop_port = rig.lidars[0].difop_port;  // both on one port: nothing could tell them apart
  EXPECT_THROW(PcapScanReader(empty, rig, o), std::invalid_argument);
  EXPECT_ANY_THROW(PcapScanReader(dir.path("missing.pcap"), rig, {}));

  PcapScanReader reader(empty, rig, {});
  SensorEvent e;
  EXPECT_FALSE(reader.next(e));
  EXPECT_FALSE(reader.next(e));
  EXPECT_EQ(reader.progress(), 1.0);
}

TEST(PcapScanReader, CountsFramesThatAreNotUdpAndNeverDecodesThem) {
  test::ScratchDir dir("pcap-scan-reader");
  const std::string path = dir.path("junk.pcap");
  {
    io::PcapWriter w(path);
    std::vector<std::uint8_t> junk(1290);
    for (int i = 0; i < 50; ++i) {
      for (std::size_t k = 0; k < junk.size(); ++k)
        junk[k] = static_cast<std::uint8_t>((k * 131 + static_cast<std::size_t>(i) * 7) & 0xFF);
      w.write(1'000'000'000LL * (i + 1), junk);
    }
    w.close();
  }
  PcapScanReader reader(path, default_rig(), {});
  SensorEvent e;
  EXPECT_FALSE(reader.next(e));
  EXPECT_EQ(reader.stats().frames, 50u);
  EXPECT_EQ(reader.stats().not_udp + reader.stats().other_datagrams, 50u);
  EXPECT_EQ(reader.stats().lidar.msop_accepted, 0u);
}

// SOURCE.md of the capture: 3000 MSOP packets (40 rotations x 75) on port 2244 and 40 DIFOP on
// 7788, no counter gaps. The rig's lidar_h has MSOP on 6699 (DIFOP 7788 like the capture), so the
// MSOP port must be overridden.
TEST(PcapScanReader, RealRs16CaptureDecodesEveryPacketWithItsPorts) {
  const std::string pcap = washing_house_pcap();
  if (pcap.empty()) GTEST_SKIP() << "rs16-washing-house capture not present under ARMAP_SHARED_DATA";
  const config::RigConfig rig = default_rig();
  {
    PcapScanReader wrong_ports(pcap, rig, {});
    SensorEvent e;
    EXPECT_FALSE(wrong_ports.next(e));
    EXPECT_EQ(wrong_ports.stats().other_datagrams, 3000u);
    EXPECT_EQ(wrong_ports.stats().lidar.difop_accepted, 40u);
  }
  PcapScanOptions o;
  o.overrides.msop_port = 2244;
  o.overrides.difop_port = 7788;
  PcapScanReader reader(pcap, rig, o);
  EXPECT_EQ(reader.rig().lidars[0].msop_port, 2244);
  const std::vector<SensorEvent> scans = read_scans(reader);
  const PcapScanStats& s = reader.stats();
  EXPECT_EQ(s.frames, 3040u);
  EXPECT_EQ(s.lidar.difop_accepted, 40u);
  EXPECT_EQ(s.lidar.lost_packets, 0u);
  // Packets before the first DIFOP are refused (no nominal angles asked for); at most one
  // rotation's worth, since DIFOP comes every 100 ms.
  EXPECT_GE(s.lidar.msop_accepted, 3000u - 75u);
  EXPECT_EQ(s.lidar.msop_accepted + s.lidar.msop_rejected, 3000u);
  std::uint64_t packets = 0, complete = 0;
  for (const SensorEvent& e : scans) {
    packets += e.scan.packets;
    complete += e.scan.complete ? 1 : 0;
    EXPECT_EQ(e.scan.lidar_id, 0);
    // A small room: most of 28,800 rays of a rotation return.
    if (e.scan.complete) {
      EXPECT_GT(e.scan.points.size(), 10'000u);
    }
  }
  // A packet whose blocks straddle the cut azimuth counts in both rotations it feeds.
  EXPECT_GE(packets, s.lidar.msop_accepted);
  EXPECT_LE(packets, s.lidar.msop_accepted + scans.size());
  // Cut at azimuth 0: at most the first and the last rotation are partial.
  EXPECT_GE(complete, 38u);
  EXPECT_LE(scans.size(), 41u);
}

}  // namespace
}  // namespace armap::bundle_input
