#include "run_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "armap/config/mounts_file.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/eval/association.hpp"
#include "armap/eval/depth_accuracy.hpp"
#include "armap/eval/map_accuracy.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/png.hpp"
#include "armap/mapping/image_poses_file.hpp"
#include "armap/stable_map/map_eval.hpp"
#include "map_evaluation.hpp"
#include "report.hpp"

namespace armap::tools {
namespace {

namespace fs = std::filesystem;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kGhostMatchM = 0.05;  // map_eval.hpp's d: a point this near the static surface is static

std::string path_in(const std::string& dir, const char* name) { return (fs::path(dir) / name).string(); }

nlohmann::json pose_error(const Pose3d& truth, const Pose3d& est) {
  const Pose3d e = truth.inverse() * est;
  return {{"translation_m", e.translation().norm()}, {"rotation_deg", so3_log(e.rotation()).norm() * kRadToDeg}};
}

// The mounts piece: each lidar of mounts.yaml against the true mount, and (two or more lidars) each
// one relative to the first, which is what a mapping can observe without an external reference.
nlohmann::json evaluate_mounts(const std::string& mounts_path, const std::string& truth_path, std::string& table) {
  const std::vector<config::MountEstimate> est = config::load_mounts(mounts_path);
  const config::RigConfig truth = config::load_rig_config(truth_path);
  nlohmann::json lidars = nlohmann::json::array();
  const Pose3d* first_est = nullptr;
  const config::LidarConfig* first_truth = nullptr;
  for (const config::MountEstimate& m : est) {
    const int k = truth.lidar_index(m.id);
    if (k < 0) throw std::runtime_error(mounts_path + ": lidar " + m.id + " is not in " + truth_path);
    const config::LidarConfig& t = truth.lidars[static_cast<std::size_t>(k)];
    nlohmann::json j = {{"id", m.id}, {"absolute", pose_error(t.T_base_lidar, m.T_base_lidar)}};
    if (first_est == nullptr) {
      first_est = &m.T_base_lidar;
      first_truth = &t;
    } else {
      j["relative_to"] = first_truth->id;
      j["relative"] = pose_error(first_truth->T_base_lidar.inverse() * t.T_base_lidar,
                                 first_est->inverse() * m.T_base_lidar);
    }
    const nlohmann::json& a = j["absolute"];
    table += line("%-22s %s: %.2f mm  %.3f deg off the true mount", "mount", m.id.c_str(),
                  1000 * a["translation_m"].get<double>(), a["rotation_deg"].get<double>());
    if (j.contains("relative")) {
      table += line("; relative to %s %.2f mm  %.3f deg", first_truth->id.c_str(),
                    1000 * j["relative"]["translation_m"].get<double>(), j["relative"]["rotation_deg"].get<double>());
    }
    table += "\n";
    lidars.push_back(j);
  }
  return {{"file", mounts_path}, {"lidars", lidars}};
}

// A JSON file, or std::runtime_error "PATH: not JSON: ...".
nlohmann::json read_json_file(const std::string& path) {
  std::ifstream f(path);
  nlohmann::json j;
  try {
    f >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not JSON: " + e.what());
  }
  return j;
}

Pose3d truth_at(const std::vector<eval::StampedPose>& gt, double t_s, const std::string& what) {
  const eval::StampedPose probe{t_s, Pose3d::identity()};
  const std::vector<eval::PosePair> pair = eval::associate(std::span(&probe, 1), gt, 0.02);
  if (pair.empty()) throw std::runtime_error(what + ": stamp " + std::to_string(t_s) + " s is outside the ground truth");
  return pair.front().ref;
}

std::array<double, 4> numbers(const nlohmann::json& j, std::size_t n, const std::string& what) {
  if (!j.is_array() || j.size() != n) throw std::runtime_error(what + ": expected " + std::to_string(n) + " numbers");
  std::array<double, 4> v{};
  for (std::size_t i = 0; i < n; ++i) {
    if (!j[i].is_number()) throw std::runtime_error(what + ": expected numbers");
    v[i] = j[i].get<double>();
  }
  return v;
}

// The loops piece: every candidate's registered T_older_newer against the true relative pose of
// the base at its two stamps; precision over the accepted, and two recalls: over the candidates
// whose registration was right, and over the true revisits (core/loop/README.md: at least half of
// each submap on the other at the true pose). The overlap of a right registration is the one its
// verification measured (`signals.inlier_ratio`, `signals.target_overlap`: within 0.1 m / 1 deg of
// the truth it is the overlap there); a wrong registration, or a candidate without signals, counts
// as a true revisit, missed: what cannot be measured is not let off.
nlohmann::json evaluate_loops(const std::string& loops_path, const std::string& truth_path, std::string& table) {
  nlohmann::json loops = read_json_file(loops_path);
  // armap-map writes core/loop's document ({"format": "armap-loops", "candidates": [...]}); a bare
  // array of candidates is read too.
  if (loops.is_object() && loops.contains("candidates")) loops = nlohmann::json(loops["candidates"]);
  if (!loops.is_array()) throw std::runtime_error(loops_path + ": expected an armap-loops document or an array of loop candidates");
  const std::vector<eval::StampedPose> gt = eval::load_tum_trajectory(truth_path);
  std::size_t accepted = 0, accepted_wrong = 0, right = 0, right_accepted = 0, revisits = 0, revisits_accepted = 0;
  nlohmann::json wrong = nlohmann::json::array();
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const nlohmann::json& c = loops[i];
    const std::string what = loops_path + ": candidate " + std::to_string(i);
    const char* pose_key = c.is_object() && c.contains("registered_T_older_newer") ? "registered_T_older_newer" : "T_older_newer";
    for (const char* key : {"older", "newer", "accepted", pose_key, "older_stamp_s", "newer_stamp_s"}) {
      if (!c.is_object() || !c.contains(key)) throw std::runtime_error(what + ": no \"" + key + "\"");
    }
    if (!c["accepted"].is_boolean() || !c["older_stamp_s"].is_number() || !c["newer_stamp_s"].is_number()) {
      throw std::runtime_error(what + ": accepted must be true/false and the stamps numbers");
    }
    const auto t = numbers(c[pose_key].value("t", nlohmann::json()), 3, what + " T_older_newer.t");
    const auto q = numbers(c[pose_key].value("q", nlohmann::json()), 4, what + " T_older_newer.q");
    const Eigen::Quaterniond rot(q[3], q[0], q[1], q[2]);
    if (std::abs(rot.norm() - 1.0) > 1e-3) throw std::runtime_error(what + ": T_older_newer.q is not a unit quaternion");
    const Pose3d est(rot, Eigen::Vector3d(t[0], t[1], t[2]));
    const Pose3d truth = truth_at(gt, c["older_stamp_s"].get<double>(), what).inverse() *
                         truth_at(gt, c["newer_stamp_s"].get<double>(), what);
    const nlohmann::json err = pose_error(truth, est);
    const bool is_right = err["translation_m"].get<double>() <= kLoopWrongTranslationM &&
                          err["rotation_deg"].get<double>() <= kLoopWrongRotationDeg;
    const bool is_accepted = c["accepted"].get<bool>();
    right += is_right;
    accepted += is_accepted;
    right_accepted += is_right && is_accepted;
    bool shares_half = true;
    if (is_right && c.contains("signals") && c["signals"].is_object()) {
      const nlohmann::json& s = c["signals"];
      if (s.contains("inlier_ratio") && s["inlier_ratio"].is_number() && s.contains("target_overlap") &&
          s["target_overlap"].is_number()) {
        shares_half = s["inlier_ratio"].get<double>() >= kTrueRevisitOverlap &&
                      s["target_overlap"].get<double>() >= kTrueRevisitOverlap;
      }
    }
    revisits += shares_half;
    revisits_accepted += shares_half && is_right && is_accepted;
    if (is_accepted && !is_right) {
      ++accepted_wrong;
      wrong.push_back({{"index", i}, {"older", c["older"]}, {"newer", c["newer"]}, {"error", err}});
    }
  }
  const double precision = accepted > 0 ? double(accepted - accepted_wrong) / double(accepted) : 1.0;
  const double recall = right > 0 ? double(right_accepted) / double(right) : 0.0;
  const double revisit_recall = revisits > 0 ? double(revisits_accepted) / double(revisits) : 0.0;
  table += line("%-22s %zu candidates, %zu accepted, %zu wrong accepted (> %.2f m or %.1f deg): precision %.3f\n",
                "loops", loops.size(), accepted, accepted_wrong, kLoopWrongTranslationM, kLoopWrongRotationDeg,
                precision);
  table += line("%-22s %zu of %zu candidates registered right were accepted: recall %.3f\n", "loops recall",
                right_accepted, right, recall);
  table += line("%-22s %zu of %zu true revisits (>= %.0f %% of each submap on the other) were accepted: recall %.3f\n",
                "loops revisit recall", revisits_accepted, revisits, 100.0 * kTrueRevisitOverlap, revisit_recall);
  return {{"file", loops_path},
          {"candidates", loops.size()},
          {"accepted", accepted},
          {"accepted_wrong", accepted_wrong},
          {"precision", precision},
          {"registered_right", right},
          {"registered_right_accepted", right_accepted},
          {"recall", recall},
          {"true_revisits", revisits},
          {"true_revisits_accepted", revisits_accepted},
          {"revisit_recall", revisit_recall},
          {"true_revisit_overlap", kTrueRevisitOverlap},
          {"wrong_translation_m", kLoopWrongTranslationM},
          {"wrong_rotation_deg", kLoopWrongRotationDeg},
          {"wrong_accepted", wrong}};
}

// The ghosts piece: map points near a person's swept cylinder and far from the static surface.
// They are also written to ghosts_path (the map's frame, with their observation counts), for a
// look in CloudCompare at where the map keeps people.
nlohmann::json evaluate_ghosts(const std::string& map_path, const std::string& gt_map, const std::string& dynamic,
                               const Pose3d& T_gt_est, const std::string& ghosts_path, std::string& table) {
  const io::PointCloud map = io::read_ply(map_path);
  const std::vector<Eigen::Vector3f> points = eval::transform_points(map.points, T_gt_est);
  const stable_map::MapLabeler labeler(io::read_ply(gt_map).points, stable_map::load_person_tracks(dynamic), kGhostMatchM);
  std::size_t n = 0, noise = 0;
  io::PointCloud ghosts;
  const bool counts = map.observations.size() == map.points.size();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) continue;
    ++n;
    const stable_map::Label l = labeler.label_swept(p);
    noise += l == stable_map::Label::kNoise;
    if (l != stable_map::Label::kDynamic) continue;
    ghosts.points.push_back(map.points[i]);
    if (counts) ghosts.observations.push_back(map.observations[i]);
  }
  const std::size_t n_ghosts = ghosts.size();
  io::write_ply(ghosts_path, ghosts);
  const double ghost_share = n > 0 ? double(n_ghosts) / double(n) : 0.0;
  const double noise_share = n > 0 ? double(noise) / double(n) : 0.0;
  table += line("%-22s %.3f %% ghosts (%zu), %.3f %% neither static nor near a person (%zu), of %zu points\n",
                "map ghosts", 100 * ghost_share, n_ghosts, 100 * noise_share, noise, n);
  return {{"points", n},
          {"ghosts", n_ghosts},
          {"ghost_share", ghost_share},
          {"ghosts_ply", ghosts_path},
          {"noise", noise},
          {"noise_share", noise_share},
          {"match_distance_m", kGhostMatchM},
          {"sa_da", "skipped: SA and DA need the stitched scans before fusion, which DIR does not hold"}};
}

// The images piece: each lens pose of image_poses.json, moved onto the truth by the trajectory's
// alignment, against the true base pose at its shutter times the lens's true mount
// (extrinsics.yaml, by lens index): what an AR app placing content through these images would
// be off by.
nlohmann::json evaluate_images(const std::string& poses_path, const std::string& truth_path,
                               const std::string& extrinsics_path, const Pose3d& T_gt_est, std::string& table) {
  const nlohmann::json document = read_json_file(poses_path);
  const std::vector<mapping::LensPose> poses = mapping::parse_image_poses(document, poses_path);
  const config::RigConfig truth_rig = config::load_rig_config(extrinsics_path);
  const std::vector<eval::StampedPose> gt = eval::load_tum_trajectory(truth_path);
  std::vector<double> t_err, r_err;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const mapping::LensPose& p = poses[i];
    const std::string what = poses_path + ": images[" + std::to_string(i) + "]";
    if (p.lens < 0 || static_cast<std::size_t>(p.lens) >= truth_rig.camera.lenses.size()) {
      throw std::runtime_error(what + ": lens " + std::to_string(p.lens) + " is not in " + extrinsics_path);
    }
    const Pose3d truth = truth_at(gt, tst_to_seconds(p.tst_us), what) *
                         truth_rig.camera.lenses[static_cast<std::size_t>(p.lens)].T_base_cam;
    const Pose3d est = T_gt_est * p.T_map_cam;
    t_err.push_back((est.translation() - truth.translation()).norm());
    r_err.push_back(rotation_angle_between(est.rotation(), truth.rotation()) * 180.0 / std::numbers::pi);
  }
  const eval::ErrorStats t = eval::error_stats(t_err), rot = eval::error_stats(r_err);
  table += line("%-22s %zu lens poses: translation mean %.1f median %.1f max %.1f mm, rotation mean %.3f max %.3f deg\n",
                "images", poses.size(), 1000 * t.mean, 1000 * t.median, 1000 * t.max, rot.mean, rot.max);
  return {{"file", poses_path},
          {"lens_poses", poses.size()},
          {"translation_m", {{"mean", t.mean}, {"median", t.median}, {"rmse", t.rmse}, {"max", t.max}}},
          {"rotation_deg", {{"mean", rot.mean}, {"median", rot.median}, {"rmse", rot.rmse}, {"max", rot.max}}}};
}

// Every depth map under depth_dir against the file of the same relative name under truth_dir
// (<capture id>/lens<k>.png), pooled; a map without a true one is listed, not measured.
nlohmann::json evaluate_depth_maps(const std::string& depth_dir, const std::string& truth_dir, std::string& table) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(depth_dir)) {
    if (e.is_regular_file() && e.path().extension() == ".png") files.push_back(fs::relative(e.path(), depth_dir));
  }
  std::sort(files.begin(), files.end());
  eval::DepthAccuracyPool pool;
  nlohmann::json without_truth = nlohmann::json::array();
  for (const fs::path& rel : files) {
    const fs::path true_file = fs::path(truth_dir) / rel;
    if (!fs::is_regular_file(true_file)) {
      without_truth.push_back(rel.string());
      continue;
    }
    const io::Gray16Image est = io::read_png_gray16((fs::path(depth_dir) / rel).string());
    const io::Gray16Image gt = io::read_png_gray16(true_file.string());
    if (est.width != gt.width || est.height != gt.height) {
      throw std::runtime_error((fs::path(depth_dir) / rel).string() + " is " + std::to_string(est.width) + " x " +
                               std::to_string(est.height) + ", its truth " + true_file.string() + " " +
                               std::to_string(gt.width) + " x " + std::to_string(gt.height));
    }
    pool.add(est.values, gt.values);
  }
  const eval::DepthAccuracy a = pool.total();
  table += line("%-22s %zu maps: |error| mean %.1f median %.1f mm, %.1f %% within 5 cm, %.1f %% within 10 cm; "
                "%.2f %% invented, %.1f %% of the truth missing\n",
                "depth", pool.images(), 1000 * a.mean_abs_m, 1000 * a.median_abs_m, 100 * a.share_within_5cm(),
                100 * a.share_within_10cm(), 100 * a.share_invented(), 100 * a.share_missing());
  return {{"maps", pool.images()},
          {"without_truth", without_truth},
          {"convention", "ray range, mm, 0 = none"},
          {"pixels", a.pixels},
          {"pixels_with_true_depth", a.truth_pixels},
          {"pixels_compared", a.both},
          {"abs_error_m", {{"mean", a.mean_abs_m}, {"median", a.median_abs_m}}},
          {"share_within_5cm", a.share_within_5cm()},
          {"share_within_10cm", a.share_within_10cm()},
          {"share_invented", a.share_invented()},
          {"share_of_truth_missing", a.share_missing()}};
}

}  // namespace

void evaluate_run_pieces(const RunEvalRequest& r, nlohmann::json& json, std::string& table,
                         ProgressReporter& progress) {
  const std::string truth = path_in(r.bundle_dir, "ground_truth");
  nlohmann::json skipped = nlohmann::json::object();
  const std::string map_ply = path_in(r.run_dir, "map.ply");
  if (r.skip_map) {
    skipped["map"] = "--no-map";
  } else if (fs::is_regular_file(map_ply) && !fs::is_regular_file(path_in(truth, "map.ply"))) {
    // A bundle simulated with --no-map has a true trajectory but no true surface: the trajectory
    // is still measured, and the map is said to be unmeasured, not passed off as measured.
    const std::string why = "no ground truth " + path_in(truth, "map.ply") + " to measure " + map_ply + " against";
    skipped["map"] = why;
    skipped["ghosts"] = why;
  } else if (fs::is_regular_file(map_ply)) {
    const std::string gt_map = path_in(truth, "map.ply");
    MapEvalRequest m;
    m.gt_path = gt_map;
    m.est_path = map_ply;
    m.T_gt_est_initial = r.T_gt_est;
    m.align = r.align_map;
    m.out_dir = r.run_dir;
    MapEvalOutcome out = evaluate_map_files(m, progress, 0.1, 0.8);
    json["map"] = out.json;
    table += out.table;
    const std::string dynamic = path_in(truth, "dynamic.jsonl");
    // A point on the surface is within s / sqrt(2) of a sample of a grid of spacing s: beyond
    // 5 cm * sqrt(2) the labeler would call static points noise.
    const double spacing = out.json["gt_spacing_m"].get<double>();
    if (spacing > kGhostMatchM * std::numbers::sqrt2) {
      skipped["ghosts"] = line("the truth is sampled every %.3f m, too coarse to tell a static point within %.2f m "
                               "(simulate with --map-spacing %.2f or finer)",
                               spacing, kGhostMatchM, kGhostMatchM);
    } else if (fs::is_regular_file(dynamic)) {
      progress.update(0.85, "ghosts", 0, "points");
      json["ghosts"] = evaluate_ghosts(map_ply, gt_map, dynamic, out.T_gt_est, path_in(r.run_dir, "ghosts.ply"), table);
    } else {
      skipped["ghosts"] = "no " + dynamic;
    }
  } else {
    skipped["map"] = "no " + map_ply;
    skipped["ghosts"] = "no " + map_ply;
  }

  // The mesh's vertices measured as a map is (mesh.ply's vertex element; the faces are skipped):
  // how far the surface Poisson made is from the true one, and how much of the seen surface it covers.
  const std::string mesh_ply = path_in(r.run_dir, "mesh.ply");
  if (r.skip_map) {
    skipped["mesh"] = "--no-map";
  } else if (!fs::is_regular_file(mesh_ply)) {
    skipped["mesh"] = "no " + mesh_ply;
  } else if (!fs::is_regular_file(path_in(truth, "map.ply"))) {
    skipped["mesh"] = "no ground truth " + path_in(truth, "map.ply") + " to measure " + mesh_ply + " against";
  } else {
    MapEvalRequest m;
    m.gt_path = path_in(truth, "map.ply");
    m.est_path = mesh_ply;
    m.T_gt_est_initial = r.T_gt_est;
    m.align = r.align_map;
    m.out_dir = path_in(r.run_dir, "mesh_eval");
    fs::create_directories(m.out_dir);
    table += "mesh: its vertices against the truth (pictures in mesh_eval/)\n";
    MapEvalOutcome out = evaluate_map_files(m, progress, 0.8, 0.85);
    json["mesh"] = out.json;
    table += out.table;
  }

  const std::string mounts = path_in(r.run_dir, "mounts.yaml");
  if (fs::is_regular_file(mounts)) {
    const std::string extrinsics = path_in(truth, "extrinsics.yaml");
    if (fs::is_regular_file(extrinsics)) {
      json["mounts"] = evaluate_mounts(mounts, extrinsics, table);
    } else {
      skipped["mounts"] = "no ground truth " + extrinsics + " to measure " + mounts + " against";
    }
  } else {
    skipped["mounts"] = "no " + mounts;
  }

  const std::string images = path_in(r.run_dir, "image_poses.json");
  if (fs::is_regular_file(images)) {
    const std::string extrinsics = path_in(truth, "extrinsics.yaml");
    if (fs::is_regular_file(extrinsics)) {
      json["images"] = evaluate_images(images, path_in(truth, "trajectory.tum"), extrinsics, r.T_gt_est, table);
    } else {
      skipped["images"] = "no ground truth " + extrinsics + " to measure " + images + " against";
    }
  } else {
    skipped["images"] = "no " + images;
  }

  const std::string depth_dir = path_in(r.run_dir, "depth");
  if (!fs::is_directory(depth_dir)) {
    skipped["depth"] = "no " + depth_dir;
  } else if (!fs::is_directory(path_in(truth, "depth"))) {
    skipped["depth"] = "no ground truth " + path_in(truth, "depth") + " to measure " + depth_dir + " against";
  } else {
    progress.update(0.9, "depth maps", 0, "images");
    json["depth"] = evaluate_depth_maps(depth_dir, path_in(truth, "depth"), table);
  }

  const std::string loops = path_in(r.run_dir, "loops.json");
  if (fs::is_regular_file(loops)) {
    progress.update(0.95, "loops", 0, "candidates");
    json["loops"] = evaluate_loops(loops, path_in(truth, "trajectory.tum"), table);
  } else {
    skipped["loops"] = "no " + loops;
  }
  for (const auto& [piece, why] : skipped.items()) {
    table += line("%-22s skipped (%s)\n", piece.c_str(), why.get<std::string>().c_str());
  }
  json["skipped"] = skipped;
}

}  // namespace armap::tools
