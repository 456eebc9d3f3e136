// Features of the real RS-16 capture (rs16-washing-house: 40 rotations indoors, single return),
// read as the tools read a recording: drivers/net PcapSource -> Rs16Stream. No ground truth, so
// the checks are what a room must give: edges that line up vertically across rings (the room's
// vertical corners and door frames are vertical lines; a vertical line meets every ring at the
// same azimuth), feature counts in the band the selection limits allow, nothing non-finite.
// Skipped when $ARMAP_SHARED_DATA does not hold the capture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/net/pcap_source.hpp"
#include "armap/robosense/rs16_stream.hpp"
#include "armap/features/feature_extractor.hpp"

namespace armap::features {
namespace {

constexpr const char* kCapture = "rs16-washing-house/rs16_washing_house.pcap";
constexpr double kShiftRad = 7.0 * std::numbers::pi / 180.0;

std::string env_path(const char* var, const std::string& rel) {
  const char* root = std::getenv(var);
  if (!root || !*root) return "";
  const std::filesystem::path p = std::filesystem::path(root) / rel;
  return std::filesystem::exists(p) ? p.string() : "";
}

std::vector<Scan> decode_capture(const std::string& pcap, const std::string& rig_path) {
  config::LidarConfig lidar = config::load_rig_config(rig_path).lidars.at(0);
  lidar.msop_port = 2244;  // this unit's configured ports (its DIFOP says so)
  lidar.difop_port = 7788;
  lidar.scan_cut_azimuth_rad = 8.5 * std::numbers::pi / 180.0;  // whole rotations (see the driver's test)
  robosense::Rs16Stream stream(lidar, 0);
  net::PcapSource source(pcap);
  net::DatagramBatch batch;
  std::vector<Scan> scans;
  Scan s;
  while (source.next(batch) > 0) {
    for (const net::Datagram& d : batch) {
      if (d.dst.port == lidar.msop_port) stream.on_msop(d.payload());
      if (d.dst.port == lidar.difop_port) stream.on_difop(d.payload());
      while (stream.take_scan(s)) scans.push_back(s);
    }
  }
  stream.finish();
  while (stream.take_scan(s)) scans.push_back(s);
  return scans;
}

// Edges with an edge on the ring above or below within 1 deg of azimuth (after turning that
// ring by shift_rad) and 10 % of horizontal range: one point of a vertical line seen by two beams.
// With a shift of some degrees the same count measures chance coincidences.
double stacked_edges(const std::vector<LidarPoint>& edges, double shift_rad) {
  double stacked = 0;
  for (const LidarPoint& a : edges) {
    const double az = std::atan2(static_cast<double>(a.y), static_cast<double>(a.x)), ra = std::hypot(static_cast<double>(a.x), static_cast<double>(a.y));
    for (const LidarPoint& b : edges) {
      if (std::abs(static_cast<int>(a.ring) - static_cast<int>(b.ring)) != 1) continue;
      const double d = std::remainder(std::atan2(static_cast<double>(b.y), static_cast<double>(b.x)) + shift_rad - az, 2.0 * std::numbers::pi);
      if (std::fabs(d) < std::numbers::pi / 180.0 && std::fabs(std::hypot(static_cast<double>(b.x), static_cast<double>(b.y)) - ra) < 0.1 * ra) {
        stacked += 1;
        break;
      }
    }
  }
  return stacked;
}

TEST(FeaturesRealCapture, WashingHouseEdgesAreVerticalLines) {
  const std::string pcap = env_path("ARMAP_SHARED_DATA", kCapture);
  if (pcap.empty()) GTEST_SKIP() << "real capture not found: set ARMAP_SHARED_DATA (" << kCapture << ")";
  const std::vector<Scan> scans = decode_capture(pcap, env_path("ARMAP_SOURCE_DIR", "firmware_config/rig.yaml"));
  ASSERT_EQ(scans.size(), 40u);

  FeatureExtractor fx;
  ScanFeatures f;
  double edges = 0, planars = 0, stacked = 0, stacked_shifted = 0;
  for (const Scan& scan : scans) {
    fx.extract(scan, f);
    edges += static_cast<double>(f.edges.size());
    planars += static_cast<double>(f.planars.size());
    for (const auto* v : {&f.edges, &f.planars}) {
      for (const LidarPoint& p : *v) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    }
    stacked += stacked_edges(f.edges, 0.0);
    stacked_shifted += stacked_edges(f.edges, kShiftRad);
  }
  const double n = static_cast<double>(scans.size());
  RecordProperty("edges_per_scan", std::to_string(edges / n));
  RecordProperty("planars_per_scan", std::to_string(planars / n));
  RecordProperty("stacked_edge_fraction", std::to_string(stacked / edges));
  // Measured on this capture: 310 edges and 3655 planars per scan, 60 % of the edges stacked against
  // 8.5 % by chance (the same count with one ring turned by 7 deg). The bounds: a room's four
  // vertical corners alone, seen by all 16 rings, give >= 64 edges; the selection caps edges at
  // 16 rings x 6 sectors x 4 and planars at 16 x 6 x 40; registration wants >= a few hundred
  // planars; a room of vertical corners stacks most edges, far above chance.
  const double edge_cap = 16.0 * fx.params().sectors_per_ring * fx.params().max_edges_per_sector;
  const double planar_cap = 16.0 * fx.params().sectors_per_ring * fx.params().max_planars_per_sector;
  EXPECT_GE(edges / n, 64.0);
  EXPECT_LE(edges / n, edge_cap);
  EXPECT_GE(planars / n, 1000.0);
  EXPECT_LE(planars / n, planar_cap);
  EXPECT_GT(stacked / edges, 0.4);
  EXPECT_GT(stacked / edges, 3.0 * stacked_shifted / edges);
  RecordProperty("stacked_fraction_shifted_7deg", std::to_string(stacked_shifted / edges));
  std::printf("edges/scan %.1f planars/scan %.1f stacked %.3f shifted %.3f\n", edges / n, planars / n, stacked / edges,
              stacked_shifted / edges);
}

}  // namespace
}  // namespace armap::features
