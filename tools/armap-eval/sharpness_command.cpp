#include "sharpness_command.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "armap/eval/map_sharpness.hpp"
#include "armap/eval/odometry_map.hpp"
#include "armap/io/ply.hpp"
#include "armap/tools/number_options.hpp"

namespace armap::tools {
namespace {

nlohmann::json to_json(const eval::SharpnessResult& r) {
  return {{"points", r.points},     {"queries", r.queries}, {"planes", r.planes}, {"mean_m", r.mean_m},
          {"median_m", r.median_m}, {"p90_m", r.p90_m},     {"rms_m", r.rms_m}};
}

void print_row(const char* what, const eval::SharpnessResult& r) {
  std::printf("%-22s %9zu %8zu %8zu   %7.4f %8.4f %7.4f %7.4f\n", what, r.points, r.queries, r.planes, r.mean_m,
              r.median_m, r.p90_m, r.rms_m);
}

}  // namespace

CLI::App* declare_sharpness(CLI::App& app, SharpnessOptions& o) {
  CLI::App* sub = app.add_subcommand(
      "sharpness",
      "Prints the mean / median / p90 point-to-plane residual of an odometry run's accumulated map and, for "
      "comparison, of the middle scan alone (the sensor's own noise floor at this radius); no ground truth needed.");
  sub->add_option("ODOM_DIR", o.dir, "an odometry output folder (trajectory.tum + scans/NNNNNN.pcd)")->required();
  add_real_option(*sub, "--radius", o.params.radius_m, "neighbour radius of the plane fits, m",
                  {0.0, 10.0, true, false, "a neighbourhood, not the whole map"});
  sub->add_option("--ply", o.ply_path, "write the accumulated map (map frame) as binary PLY");
  sub->add_option("--json", o.json_path, "figures as JSON to this file (default ODOM_DIR/sharpness.json)");
  sub->add_flag("--allow-partial", o.allow_partial, "measure a run that did not complete (only trajectory.tum.partial)");
  return sub;
}

ExitCode run_sharpness(const SharpnessOptions& o) {
  const eval::SharpnessParams& params = o.params;
  const std::string& ply_path = o.ply_path;
  const std::string& dir = o.dir;
  const std::string json_path =
      o.json_path.empty() ? (std::filesystem::path(dir) / "sharpness.json").string() : o.json_path;

  const eval::OdometryMap map = eval::load_odometry_map(dir, o.allow_partial);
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
  return ExitCode::kOk;
}

}  // namespace armap::tools
