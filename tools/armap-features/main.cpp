// armap-features: edge/planar features of every lidar rotation of a capture bundle, and with
// --truth the ablation of paper fig. 8 scored against the simulator's ground truth.
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/bundle_input/lidar_datagram_router.hpp"
#include "armap/bundle_input/lidar_recording.hpp"
#include "armap/net/pcap_source.hpp"
#include "armap/features/feature_ablation.hpp"
#include "armap/features/feature_extractor.hpp"
#include "armap/features/feature_scoring.hpp"
#include "armap/features/surface_truth.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/tum.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/progress.hpp"
#include "armap/tools/tool_cli.hpp"

namespace {

namespace af = armap::features;
namespace bi = armap::bundle_input;
namespace tools = armap::tools;
using tools::ExitCode;

struct Options {
  std::string dir, rig_path;
  bool truth = false, uncapped = false, quiet = false;
  double radius_m = af::SurfaceTruthParams{}.radius_m;
  std::uint64_t max_scans = ~0ULL;
  af::FeatureParams base;
};

void declare_options(CLI::App& app, Options& o) {
  app.add_option("BUNDLE", o.dir, "the capture bundle; both lidars are decoded")->required();
  app.add_flag("--truth", o.truth,
               "run the ablation configurations and score each against BUNDLE/ground_truth (trajectory.tum, "
               "extrinsics.yaml, map.ply); without it: features per scan with the default parameters");
  app.add_flag("--uncapped", o.uncapped,
               "no per-sector limit: every point eq. 3/4 accept is a feature (the classification alone, as in the "
               "paper's fig. 8)");
  app.add_option("--rig", o.rig_path, "rig file instead of the one copied into the manifest");
  tools::add_real_option(app, "--radius", o.radius_m,
                         "ground-truth neighbourhood radius, m (2.5 x 0.05 m map spacing + 3 x 1 cm noise; use ~0.08 "
                         "with armap-sim --map-spacing 0.02)",
                         {0.0, 10.0, true, false, "a neighbourhood, not the whole map"});
  tools::add_uint_option(app, "--max-scans", o.max_scans, "stop after N rotations (all lidars together)",
                         {1, ~0ULL, "at least one rotation"})
      ->default_str("all");
  const tools::RealRange threshold{0.0, 1e6, false, false, "a non-negative threshold"};
  tools::add_real_option(app, "--alpha-planar", o.base.alpha_planar, "base alpha_p (eq. 3)", threshold);
  tools::add_real_option(app, "--alpha-edge", o.base.alpha_edge, "base alpha_e (eq. 3)", threshold);
  tools::add_real_option(app, "--min-range", o.base.min_range_m, "base min_range_m, m",
                         {0.0, o.base.max_range_m, false, true, "below the extractor's max_range_m"});
  tools::add_real_option(app, "--min-edge-offset", o.base.min_edge_offset_m, "base min_edge_offset_m, m (0: off)",
                         threshold);
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
}

struct Config {
  std::string name;
  af::FeatureExtractor extractor;
  af::FeatureScore score;
  af::FeatureCounts totals;
};

ExitCode run(const Options& o) {
  const bool truth = o.truth;
  const double radius_m = o.radius_m;
  const std::uint64_t max_scans = o.max_scans;
  af::FeatureParams base = o.base;
  if (o.uncapped) base.max_edges_per_sector = base.max_planars_per_sector = 1 << 30;
  const std::string& dir = o.dir;
  tools::ProgressReporter progress("armap-features", o.quiet);

  const bi::LidarRecording recording = bi::open_lidar_recording(dir, o.rig_path);
  if (!recording.is_bundle) throw std::runtime_error(dir + ": not a directory");
  for (const std::string& w : recording.warnings) std::fprintf(stderr, "armap-features: warning: %s\n", w.c_str());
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
    progress.update(0.0, "reading map.ply", 0, "");
    armap::io::PointCloud map = armap::io::read_ply(gt + "/map.ply");
    if (map.normals.size() != map.points.size()) throw std::runtime_error("map.ply has no normals");
    af::SurfaceTruthParams sp;
    sp.radius_m = radius_m;
    surface = std::make_unique<af::SurfaceTruth>(map.points, map.normals, sp);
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
        c.totals += features.counts;
        if (truth) af::score_scan_features(features, scan.stamp_tst_us, T_base_lidar[li], *poses, *surface, c.score);
      }
    }
  };
  // Progress by bytes through lidar.pcap, or by --max-scans.
  const auto size = static_cast<double>(std::filesystem::file_size(recording.pcap_path));
  armap::net::DatagramBatch batch;
  while (scans < max_scans && source.next(batch)) {
    const double by_bytes = static_cast<double>(source.file_bytes_read()) / size;
    const double by_count = static_cast<double>(scans) / static_cast<double>(max_scans);
    progress.update(std::max(by_bytes, by_count), "features", static_cast<double>(scans), "scans");
    for (const armap::net::Datagram& d : batch) {
      if (scans >= max_scans) break;
      if (const int li = router.route(d).lidar; li >= 0) drain(static_cast<std::size_t>(li));
    }
  }
  router.finish();
  for (std::size_t li = 0; li < rig.lidars.size(); ++li) drain(li);
  progress.finish();
  if (truth) std::printf("ground truth: %zu map samples, radius %.3f m\n", surface->size(), radius_m);
  std::printf("%" PRIu64 " complete scans (%" PRIu64 " partial skipped)\n", scans, skipped);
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
  return ExitCode::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("armap-features",
                     "Edge/planar features per lidar rotation of a capture bundle; with --truth the ablation of the "
                     "paper's fig. 8 scored against the simulator's ground truth (core/features/README.md).");
  Options o;
  declare_options(cli.app(), o);
  return cli.run(argc, argv, [&] { return run(o); });
}
