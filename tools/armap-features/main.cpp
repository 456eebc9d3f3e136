// armap-features: edge/planar features of every lidar rotation of a capture bundle, and with
// --truth the ablation of paper fig. 8 scored against the simulator's ground truth.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "../common/cli_args.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/drivers/bundle_input/lidar_datagram_router.hpp"
#include "armap/drivers/bundle_input/lidar_recording.hpp"
#include "armap/drivers/net/pcap_source.hpp"
#include "armap/features/feature_ablation.hpp"
#include "armap/features/feature_extractor.hpp"
#include "armap/features/feature_scoring.hpp"
#include "armap/features/surface_truth.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/tum.hpp"

namespace {

constexpr const char* kUsage =
    "usage: armap-features BUNDLE [--truth] [--uncapped] [--rig FILE] [--radius M] [--max-scans N]\n"
    "                      [--alpha-edge A] [--alpha-planar A] [--min-edge-offset M] [--min-range M]\n"
    "  Decodes both lidars of BUNDLE and extracts features from every complete rotation.\n"
    "  without --truth  features per scan with the default parameters (counts by class)\n"
    "  --truth          runs the ablation configurations and scores each against\n"
    "                   BUNDLE/ground_truth (trajectory.tum, extrinsics.yaml, map.ply)\n"
    "  --radius M       ground-truth neighbourhood radius (default 0.155 m: 2.5 x 0.05 m map\n"
    "                   spacing + 3 x 1 cm noise; use ~0.08 with --map-spacing 0.02)\n"
    "  --alpha-planar A base alpha_p (default: FeatureParams)\n"
    "  --alpha-edge A   base alpha_e (default: FeatureParams)\n"
    "  --min-range M    base min_range_m (default: FeatureParams)\n"
    "  --min-edge-offset M  base min_edge_offset_m (default: FeatureParams)\n"
    "  --max-scans N    stop after N rotations (all lidars together)\n"
    "  --uncapped       no per-sector limit: every point eq. 3/4 accept is a feature (the\n"
    "                   classification alone, as in the paper's fig. 8)\n";

namespace af = armap::features;
namespace bi = armap::bundle_input;

struct Config {
  std::string name;
  af::FeatureExtractor extractor;
  af::FeatureScore score;
  af::FeatureCounts totals;
};

void add_counts(af::FeatureCounts& a, const af::FeatureCounts& b) {
  a.points += b.points;
  a.edges += b.edges;
  a.planars += b.planars;
  a.outliers += b.outliers;
  a.depth_discontinuities += b.depth_discontinuities;
  a.occluded += b.occluded;
  a.invalid += b.invalid;
}

int run(armap::tools::CliArgs& args) {
  const bool truth = args.flag("--truth");
  const std::string rig_path = args.value("--rig", "");
  const double radius_m = args.double_value("--radius", af::SurfaceTruthParams{}.radius_m);
  const unsigned long long max_scans = args.unsigned_value("--max-scans", ~0ULL);
  af::FeatureParams base;
  base.alpha_planar = args.double_value("--alpha-planar", base.alpha_planar);
  base.alpha_edge = args.double_value("--alpha-edge", base.alpha_edge);
  base.min_range_m = args.double_value("--min-range", base.min_range_m);
  base.min_edge_offset_m = args.double_value("--min-edge-offset", base.min_edge_offset_m);
  if (args.flag("--uncapped")) base.max_edges_per_sector = base.max_planars_per_sector = 1 << 30;
  const auto pos = args.positional();
  args.reject_unknown();
  if (pos.size() != 1) throw std::runtime_error("expected one BUNDLE argument");
  const std::string dir = pos[0];

  const bi::LidarRecording recording = bi::open_lidar_recording(dir, rig_path);
  if (!recording.is_bundle) throw std::runtime_error(dir + ": not a directory");
  const armap::config::RigConfig& rig = recording.rig;
  std::vector<armap::Pose3d> T_base_lidar;
  for (const auto& l : rig.lidars) T_base_lidar.push_back(l.T_base_lidar);

  std::unique_ptr<af::SurfaceTruth> surface;
  std::unique_ptr<af::PoseTimeline> poses;
  std::vector<Config> configs;
  if (truth) {
    const std::string gt = dir + "/ground_truth";
    const armap::config::RigConfig true_rig = armap::config::load_rig_config(gt + "/extrinsics.yaml");
    if (true_rig.lidars.size() != rig.lidars.size()) throw std::runtime_error("extrinsics.yaml: lidar count differs");
    for (std::size_t i = 0; i < rig.lidars.size(); ++i) T_base_lidar[i] = true_rig.lidars[i].T_base_lidar;
    poses = std::make_unique<af::PoseTimeline>(armap::io::read_tum(gt + "/trajectory.tum"));
    std::fprintf(stderr, "reading %s/map.ply ...\n", gt.c_str());
    armap::io::PointCloud map = armap::io::read_ply(gt + "/map.ply");
    if (map.normals.size() != map.points.size()) throw std::runtime_error("map.ply has no normals");
    af::SurfaceTruthParams sp;
    sp.radius_m = radius_m;
    surface = std::make_unique<af::SurfaceTruth>(map.points, map.normals, sp);
    std::fprintf(stderr, "ground truth: %zu map samples, radius %.3f m\n", surface->size(), radius_m);
    for (const auto& np : af::ablation_configurations(base))
      configs.push_back({np.name, af::FeatureExtractor(np.params), {}, {}});
  } else {
    configs.push_back({"default", af::FeatureExtractor(base), {}, {}});
  }

  armap::net::PcapSource source(recording.pcap_path, bi::lidar_pcap_options(rig, bi::LidarMatch::kSenderAndPort));
  bi::LidarDatagramRouter router(rig, source.bindings());
  armap::Scan scan;
  af::ScanFeatures features;
  std::uint64_t scans = 0, skipped = 0;
  const auto drain = [&](std::size_t li) {
    while (scans < max_scans && router.stream(li).take_scan(scan)) {
      if (!scan.complete) {
        ++skipped;
        continue;
      }
      ++scans;
      for (Config& c : configs) {
        c.extractor.extract(scan, features);
        add_counts(c.totals, features.counts);
        if (truth) af::score_scan_features(features, scan.stamp_tst_us, T_base_lidar[li], *poses, *surface, c.score);
      }
      if (scans % 50 == 0) std::fprintf(stderr, "\r%" PRIu64 " scans", scans);
    }
  };
  armap::net::DatagramBatch batch;
  while (scans < max_scans && source.next(batch)) {
    for (const armap::net::Datagram& d : batch) {
      if (scans >= max_scans) break;
      if (const int li = router.route(d).lidar; li >= 0) drain(static_cast<std::size_t>(li));
    }
  }
  router.finish();
  for (std::size_t li = 0; li < rig.lidars.size(); ++li) drain(li);
  std::fprintf(stderr, "\r%" PRIu64 " complete scans (%" PRIu64 " partial skipped)\n", scans, skipped);
  if (scans == 0) throw std::runtime_error("no complete lidar rotation decoded");

  const double n = static_cast<double>(scans);
  if (truth) {
    std::printf(
        "| configuration | edges/scan | planars/scan | false edges | (on a plane / no surface) | false planars "
        "| (on an edge / no surface) |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
    for (const Config& c : configs) {
      const af::FeatureScore& s = c.score;
      const auto pct = [](std::uint64_t part, std::uint64_t whole) {
        return whole ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 0.0;
      };
      std::printf("| %s | %.0f | %.0f | %.1f %% | %.1f / %.1f | %.1f %% | %.1f / %.1f |\n", c.name.c_str(),
                  s.edges_per_scan(), s.planars_per_scan(), 100.0 * s.false_edge_fraction(),
                  pct(s.edges_on_plane, s.edges), pct(s.edges_no_surface, s.edges), 100.0 * s.false_planar_fraction(),
                  pct(s.planars_on_edge, s.planars), pct(s.planars_no_surface, s.planars));
    }
  } else {
    const af::FeatureCounts& t = configs[0].totals;
    std::printf("scans %" PRIu64
                ", per scan: points %.0f, edges %.0f, planars %.0f, outliers %.0f, "
                "depth discontinuities %.0f, occluded %.0f, invalid %.0f\n",
                scans, t.points / n, t.edges / n, t.planars / n, t.outliers / n, t.depth_discontinuities / n,
                t.occluded / n, t.invalid / n);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    armap::tools::CliArgs args(argc, argv, kUsage);
    return run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armap-features: %s\n", e.what());
    return 1;
  }
}
