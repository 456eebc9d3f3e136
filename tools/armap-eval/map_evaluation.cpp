#include "map_evaluation.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "armap/eval/map_accuracy.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/io/ply.hpp"
#include "map_pictures.hpp"
#include "report.hpp"
#include "visible_fallback.hpp"

namespace armap::tools {
namespace {

namespace fs = std::filesystem;
using SteadyClock = std::chrono::steady_clock;

double seconds_since(SteadyClock::time_point t) {
  return std::chrono::duration<double>(SteadyClock::now() - t).count();
}

std::string beside(const std::string& path, const char* name) {
  return (fs::path(path).parent_path() / name).string();
}

nlohmann::json pose_json(const Pose3d& T) {
  const Eigen::Quaterniond& q = T.rotation();
  const Eigen::Vector3d& t = T.translation();
  return {{"t", {t.x(), t.y(), t.z()}}, {"q", {q.x(), q.y(), q.z(), q.w()}}};
}

}  // namespace

MapEvalOutcome evaluate_map_files(const MapEvalRequest& r, ProgressReporter& progress, double f0, double f1) {
  const auto at = [&](double share) { return f0 + (f1 - f0) * share; };
  nlohmann::json seconds = nlohmann::json::object();
  MapEvalOutcome out;

  progress.update(at(0.0), "map: read", 0, "files");
  auto t = SteadyClock::now();
  if (!fs::is_regular_file(r.gt_path)) throw std::runtime_error("ground-truth map " + r.gt_path + ": no such file");
  if (!fs::is_regular_file(r.est_path)) throw std::runtime_error("estimated map " + r.est_path + ": no such file");
  io::PointCloud gt_cloud = io::read_ply(r.gt_path);
  const io::PointCloud est_cloud = io::read_ply(r.est_path);
  if (est_cloud.points.empty()) throw std::runtime_error("estimated map " + r.est_path + ": no points");
  seconds["read"] = seconds_since(t);

  progress.update(at(0.15), "map: ground-truth tree", double(gt_cloud.size()), "points");
  t = SteadyClock::now();
  const std::size_t gt_points = gt_cloud.size();
  const eval::GroundTruthSurface gt(std::move(gt_cloud.points), std::move(gt_cloud.normals));
  seconds["gt_tree"] = seconds_since(t);

  nlohmann::json align_json = {{"applied", r.align}, {"initial_T_gt_est", pose_json(r.T_gt_est_initial)}};
  std::vector<Eigen::Vector3f> estimate = eval::transform_points(est_cloud.points, r.T_gt_est_initial);
  out.T_gt_est = r.T_gt_est_initial;
  if (r.align) {
    progress.update(at(0.3), "map: align (point-to-plane ICP)", double(est_cloud.size()), "points");
    t = SteadyClock::now();
    const eval::MapAlignment a = eval::align_map(gt, estimate);
    estimate = eval::transform_points(estimate, a.T_gt_est);
    out.T_gt_est = a.T_gt_est * r.T_gt_est_initial;
    const double angle_deg = so3_log(a.T_gt_est.rotation()).norm() * 180.0 / std::numbers::pi;
    align_json.update({{"T_gt_est", pose_json(a.T_gt_est)},
                       {"translation_m", a.T_gt_est.translation().norm()},
                       {"rotation_deg", angle_deg},
                       {"iterations", a.iterations},
                       {"converged", a.converged},
                       {"points_used", a.points_used},
                       {"correspondences", a.correspondences},
                       {"rms_before_m", a.rms_before_m},
                       {"rms_after_m", a.rms_after_m}});
    seconds["align"] = seconds_since(t);
    out.table += line("%-22s |t| %.4f m  rot %.4f deg  %d iterations%s  rms %.4f -> %.4f m\n", "map alignment",
                      a.T_gt_est.translation().norm(), angle_deg, a.iterations, a.converged ? "" : " (not converged)",
                      a.rms_before_m, a.rms_after_m);
  }

  // What the walk could see: the simulator's file, or cast here, or nothing.
  std::vector<Eigen::Vector3f> visible;
  std::string visible_source = "skipped";
  std::string visible_why;
  const std::string visible_path = r.visible_path.empty() ? beside(r.gt_path, "visible_map.ply") : r.visible_path;
  t = SteadyClock::now();
  if (!r.visible_path.empty() || fs::is_regular_file(visible_path)) {
    progress.update(at(0.45), "map: read visible surface", 0, "files");
    if (!fs::is_regular_file(visible_path)) throw std::runtime_error("visible surface " + visible_path + ": no such file");
    visible = io::read_ply(visible_path).points;
    visible_source = visible_path;
  } else {
    const std::string traj = r.gt_trajectory_path.empty() ? beside(r.gt_path, "trajectory.tum") : r.gt_trajectory_path;
    const std::string rig = r.gt_extrinsics_path.empty() ? beside(r.gt_path, "extrinsics.yaml") : r.gt_extrinsics_path;
    if (fs::is_regular_file(traj) && fs::is_regular_file(rig)) {
      progress.update(at(0.45), "map: cast the walk's rays", 0, "poses");
      visible = cast_visible_surface(gt, traj, rig);
      visible_source = "ray cast from " + traj;
    } else {
      visible_why = "no visible_map.ply, and no trajectory.tum + extrinsics.yaml beside the ground truth to cast it";
    }
  }
  seconds["visible"] = seconds_since(t);

  progress.update(at(0.6), "map: errors and completeness", double(estimate.size()), "points");
  t = SteadyClock::now();
  eval::MapAccuracyParams params;
  params.ignore_above_m = r.ignore_above_m;
  params.complete_within_m = r.complete_within_m;
  const eval::MapAccuracy acc = eval::evaluate_map(gt, estimate, visible, params);
  // Near the walk and far from it: the far surface is mostly glimpsed by single rings.
  std::vector<eval::RangeCompleteness> by_range;
  const std::string walk_path = r.gt_trajectory_path.empty() ? beside(r.gt_path, "trajectory.tum") : r.gt_trajectory_path;
  if (!visible.empty() && fs::is_regular_file(walk_path)) {
    std::vector<Eigen::Vector3f> walk;
    for (const eval::StampedPose& p : eval::load_tum_trajectory(walk_path)) walk.push_back(p.pose.translation().cast<float>());
    const std::array<double, 2> ranges{10.0, 20.0};
    by_range = eval::completeness_by_range(visible, acc.visible_covered, walk, ranges);
  }
  seconds["evaluate"] = seconds_since(t);

  nlohmann::json pictures = nlohmann::json::object();
  if (!r.out_dir.empty()) {
    progress.update(at(0.9), "map: pictures", 2, "png");
    t = SteadyClock::now();
    const MapPicturePaths p = write_map_pictures(r.out_dir, estimate, acc, r.ignore_above_m);
    pictures = {{"error_topview", p.topview}, {"error_histogram", p.histogram}};
    seconds["pictures"] = seconds_since(t);
  }
  progress.update(at(1.0), "map: done", 0, "");

  const eval::MapErrorStats& s = acc.stats;
  nlohmann::json completeness = {{"source", visible_source}, {"within_m", r.complete_within_m}};
  if (visible_source == "skipped") {
    completeness["reason"] = visible_why;
  } else {
    completeness.update({{"visible_samples", acc.visible_samples},
                         {"covered_samples", acc.covered_samples},
                         {"completeness", acc.completeness}});
    nlohmann::json bands = nlohmann::json::array();
    for (const eval::RangeCompleteness& b : by_range) {
      bands.push_back({{"within_m_of_walk", b.range_m},
                       {"visible_samples", b.visible_samples},
                       {"covered_samples", b.covered_samples},
                       {"completeness", b.completeness}});
    }
    completeness["by_range"] = bands;
  }
  out.json = {{"ground_truth", r.gt_path},
              {"estimate", r.est_path},
              {"gt_points", gt_points},
              {"est_points", est_cloud.size()},
              {"distance", eval::to_string(acc.distance)},
              {"gt_spacing_m", acc.gt_spacing_m},
              {"alignment", align_json},
              {"error",
               {{"ignore_above_m", r.ignore_above_m},
                {"points", s.points},
                {"kept", s.kept},
                {"ignored", s.ignored},
                {"ignored_fraction", s.ignored_fraction},
                {"mean_m", s.mean_m},
                {"median_m", s.median_m},
                {"rms_m", s.rms_m},
                {"p90_m", s.p90_m},
                {"max_m", s.max_m}}},
              {"completeness", completeness},
              {"pictures", pictures},
              {"seconds", seconds}};

  out.table += line("%-22s %zu points against %zu ground-truth samples (%.3f m apart), %s\n", "map", s.points,
                    gt_points, acc.gt_spacing_m, eval::to_string(acc.distance));
  out.table += line("%-22s mean %.4f  median %.4f  rms %.4f  p90 %.4f m  (over %zu kept)\n", "map error", s.mean_m,
                    s.median_m, s.rms_m, s.p90_m, s.kept);
  out.table += line("%-22s %.2f %% of the points (%zu) more than %.2f m off\n", "map ignored",
                    100.0 * s.ignored_fraction, s.ignored, r.ignore_above_m);
  if (visible_source == "skipped") {
    out.table += line("%-22s skipped: %s\n", "map completeness", visible_why.c_str());
  } else {
    out.table += line("%-22s %.2f %% of %zu visible samples within %.2f m\n", "map completeness",
                      100.0 * acc.completeness, acc.visible_samples, r.complete_within_m);
    for (const eval::RangeCompleteness& b : by_range) {
      out.table += line("%-22s %.2f %% of the %zu within %.0f m of the walk\n", "", 100.0 * b.completeness,
                        b.visible_samples, b.range_m);
    }
  }
  return out;
}

}  // namespace armap::tools
