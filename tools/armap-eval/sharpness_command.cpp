#include "sharpness_command.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "../common/cli_args.hpp"
#include "armap/eval/map_sharpness.hpp"
#include "armap/eval/odometry_map.hpp"
#include "armap/io/ply.hpp"

namespace armap::tools {
namespace {

constexpr const char* kUsage =
    "usage: armap-eval sharpness ODOM_DIR [--radius 0.15] [--ply OUT.ply] [--json OUT.json]\n"
    "  ODOM_DIR     an odometry output folder (trajectory.tum + scans/NNNNNN.pcd)\n"
    "  --radius R   neighbour radius of the plane fits, m (default 0.15)\n"
    "  --ply F      write the accumulated map (map frame) as binary PLY\n"
    "  --json F     figures as JSON (default ODOM_DIR/sharpness.json)\n"
    "  --allow-partial  measure a run that did not complete (only trajectory.tum.partial)\n"
    "Prints the mean / median / p90 point-to-plane residual of the accumulated map and, for\n"
    "comparison, of the middle scan alone (the sensor's own noise floor at this radius).\n";

nlohmann::json to_json(const eval::SharpnessResult& r) {
  return {{"points", r.points},     {"queries", r.queries}, {"planes", r.planes}, {"mean_m", r.mean_m},
          {"median_m", r.median_m}, {"p90_m", r.p90_m},     {"rms_m", r.rms_m}};
}

void print_row(const char* what, const eval::SharpnessResult& r) {
  std::printf("%-22s %9zu %8zu %8zu   %7.4f %8.4f %7.4f %7.4f\n", what, r.points, r.queries, r.planes, r.mean_m,
              r.median_m, r.p90_m, r.rms_m);
}

}  // namespace

int run_sharpness(int argc, char** argv) {
  CliArgs args(argc, argv, kUsage);
  eval::SharpnessParams params;
  params.radius_m = args.double_value("--radius", params.radius_m);
  const std::string ply_path = args.value("--ply", "");
  std::string json_path = args.value("--json", "");
  const bool allow_partial = args.flag("--allow-partial");
  const auto dirs = args.positional();
  args.reject_unknown();
  if (dirs.size() != 1) throw std::runtime_error("sharpness: expected one ODOM_DIR (see armap-eval sharpness --help)");
  const std::string dir = dirs[0];
  if (json_path.empty()) json_path = (std::filesystem::path(dir) / "sharpness.json").string();

  const eval::OdometryMap map = eval::load_odometry_map(dir, allow_partial);
  const std::size_t scans = map.scan_index.size();
  const std::size_t mid = scans / 2;
  const std::span<const Eigen::Vector3f> one(map.points.data() + map.scan_begin[mid],
                                             map.scan_begin[mid + 1] - map.scan_begin[mid]);
  const eval::SharpnessResult all = eval::map_sharpness(map.points, params);
  const eval::SharpnessResult single = eval::map_sharpness(one, params);

  std::printf("%s: %zu scans of %zu poses, radius %.3f m\n", dir.c_str(), scans, map.poses, params.radius_m);
  std::printf("%-22s %9s %8s %8s   %7s %8s %7s %7s\n", "", "points", "queries", "planes", "mean_m", "median_m", "p90_m",
              "rms_m");
  print_row("accumulated map", all);
  char label[48];
  std::snprintf(label, sizeof label, "scan %06zu alone", map.scan_index[mid]);
  print_row(label, single);
  if (single.mean_m > 0) std::printf("map / single scan (mean): %.2f\n", all.mean_m / single.mean_m);

  const nlohmann::json j = {
      {"odom_dir", dir},     {"radius_m", params.radius_m},
      {"scans", scans},      {"poses", map.poses},
      {"map", to_json(all)}, {"single_scan", {{"index", map.scan_index[mid]}, {"figures", to_json(single)}}}};
  std::ofstream f(json_path, std::ios::trunc);
  f << j.dump(2) << '\n';
  f.close();
  if (!f) throw std::runtime_error("cannot write " + json_path);
  if (!ply_path.empty()) {
    io::PointCloud cloud;
    cloud.points = map.points;
    io::write_ply(ply_path, cloud);
  }
  return 0;
}

}  // namespace armap::tools
