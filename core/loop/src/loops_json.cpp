#include "armap/loop/loops_json.hpp"

#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

namespace armap::loop {
namespace {

using nlohmann::json;

json pose_json(const Pose3d& T) {
  const Eigen::Vector3d& t = T.translation();
  const Eigen::Quaterniond& q = T.rotation();
  return {{"t", {t.x(), t.y(), t.z()}}, {"q", {q.x(), q.y(), q.z(), q.w()}}};
}

json difference_json(const PoseDifference& d) {
  return {{"translation_m", d.translation_m}, {"rotation_deg", d.rotation_rad * 180.0 / std::numbers::pi}};
}

const json& field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw std::invalid_argument("loops.json: " + where + "." + key + " is missing");
  return j.at(key);
}

double number(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_number()) throw std::invalid_argument("loops.json: " + where + "." + key + " is not a number");
  return v.get<double>();
}

std::vector<double> numbers(const json& j, const char* key, std::size_t n, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_array() || v.size() != n)
    throw std::invalid_argument("loops.json: " + where + "." + key + " is not an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const json& x : v) {
    if (!x.is_number()) throw std::invalid_argument("loops.json: " + where + "." + key + " holds a non-number");
    out.push_back(x.get<double>());
  }
  return out;
}

Pose3d pose_from(const json& j, const char* key, const std::string& where) {
  const json& p = field(j, key, where);
  const std::string w = where + "." + key;
  const std::vector<double> t = numbers(p, "t", 3, w), q = numbers(p, "q", 4, w);
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (!(quat.norm() > 0.5)) throw std::invalid_argument("loops.json: " + w + ".q is not a unit quaternion");
  return Pose3d(quat, Eigen::Vector3d(t[0], t[1], t[2]));
}

PoseDifference difference_from(const json& j, const char* key, const std::string& where) {
  const json& d = field(j, key, where);
  const std::string w = where + "." + key;
  return {number(d, "translation_m", w), number(d, "rotation_deg", w) * std::numbers::pi / 180.0};
}

std::string_view status_name(gicp::GicpStatus s) {
  switch (s) {
    case gicp::GicpStatus::kConverged: return "converged";
    case gicp::GicpStatus::kMaxIterations: return "max_iterations";
    case gicp::GicpStatus::kNoDescent: return "no_descent";
    case gicp::GicpStatus::kTooFewPoints: return "too_few_points";
    case gicp::GicpStatus::kTooFewCorrespondences: return "too_few_correspondences";
    case gicp::GicpStatus::kEvaluated: return "evaluated";
  }
  return "unknown";
}

gicp::GicpStatus status_from(const std::string& name, const std::string& where) {
  for (const auto s : {gicp::GicpStatus::kConverged, gicp::GicpStatus::kMaxIterations, gicp::GicpStatus::kNoDescent,
                       gicp::GicpStatus::kTooFewPoints, gicp::GicpStatus::kTooFewCorrespondences,
                       gicp::GicpStatus::kEvaluated})
    if (status_name(s) == name) return s;
  throw std::invalid_argument("loops.json: " + where + ".registration.status '" + name + "' is not a GICP status");
}

std::string text(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_string()) throw std::invalid_argument("loops.json: " + where + "." + key + " is not a string");
  return v.get<std::string>();
}

}  // namespace

json to_json(const LoopResult& r) {
  const LoopSignals& s = r.signals;
  json j;
  j["older"] = r.candidate.older;
  j["newer"] = r.candidate.newer;
  j["origin"] = std::string(origin_name(r.candidate.origin));
  j["path_between_m"] = r.candidate.path_between_m;
  j["initial_T_older_newer"] = pose_json(r.candidate.T_older_newer_initial);
  j["odometry_T_older_newer"] = pose_json(r.candidate.T_older_newer_odometry);
  j["registered_T_older_newer"] = pose_json(r.T_older_newer);
  j["verdict"] = std::string(verdict_name(r.verdict));
  j["accepted"] = r.accepted();
  j["registration"] = {{"status", std::string(status_name(s.status))},
                       {"iterations", s.iterations},
                       {"source_points", s.source_points},
                       {"target_points", s.target_points},
                       {"correspondences", s.correspondences},
                       {"inliers", s.inliers}};
  j["signals"] = {{"inlier_ratio", s.inlier_ratio},
                  {"target_overlap", s.target_overlap},
                  {"inlier_rmse_m", s.inlier_rmse_m},
                  {"fitness_sum_m2", s.fitness_sum_m2},
                  {"fitness_mean_m2", s.fitness_mean_m2},
                  {"paper_test_passes", s.paper_test_passes},
                  {"min_eigenvalue", s.min_eigenvalue},
                  {"min_eigenvalue_per_correspondence", s.min_eigenvalue_per_correspondence},
                  {"initial_to_registered", difference_json(s.initial_to_registered)},
                  {"odometry_correction", difference_json(s.odometry_correction)},
                  {"odometry_bound", {{"translation_m", s.odometry_bound.translation_m},
                                      {"rotation_deg", s.odometry_bound.rotation_rad * 180.0 / std::numbers::pi}}},
                  {"surface", {{"matched", s.surface.matched},
                               {"plane_rmse_m", s.surface.plane_rmse_m},
                               {"wall_points_newer", s.surface.wall_points_newer},
                               {"wall_inliers_newer", s.surface.wall_inliers_newer},
                               {"wall_points_older", s.surface.wall_points_older},
                               {"wall_inliers_older", s.surface.wall_inliers_older},
                               {"wall_overlap_newer", s.surface.wall_overlap_newer},
                               {"wall_overlap_older", s.surface.wall_overlap_older}}},
                  {"ambiguity", {{"tested", s.ambiguity.tested},
                                 {"starts", s.ambiguity.starts},
                                 {"distinct", s.ambiguity.distinct},
                                 {"best_alternative_inlier_share", s.ambiguity.best_alternative_inlier_share},
                                 {"best_alternative", difference_json({s.ambiguity.best_alternative_translation_m,
                                                                       s.ambiguity.best_alternative_rotation_rad})},
                                 {"ambiguous", s.ambiguity.ambiguous}}}};
  if (r.accepted()) {
    json info = json::array();
    for (int row = 0; row < 6; ++row)
      for (int col = 0; col < 6; ++col) info.push_back(r.information(row, col));
    j["information"] = info;
  }
  return j;
}

LoopResult loop_result_from_json(const json& j) {
  const std::string w = "candidate";
  LoopResult r;
  r.candidate.older = static_cast<std::size_t>(number(j, "older", w));
  r.candidate.newer = static_cast<std::size_t>(number(j, "newer", w));
  const std::string origin = text(j, "origin", w);
  if (origin == origin_name(CandidateOrigin::kOdometry)) {
    r.candidate.origin = CandidateOrigin::kOdometry;
  } else if (origin == origin_name(CandidateOrigin::kPlaceRecognition)) {
    r.candidate.origin = CandidateOrigin::kPlaceRecognition;
  } else {
    throw std::invalid_argument("loops.json: candidate.origin '" + origin + "' is not an origin");
  }
  r.candidate.path_between_m = number(j, "path_between_m", w);
  r.candidate.T_older_newer_initial = pose_from(j, "initial_T_older_newer", w);
  r.candidate.T_older_newer_odometry = pose_from(j, "odometry_T_older_newer", w);
  r.T_older_newer = pose_from(j, "registered_T_older_newer", w);
  const std::string verdict = text(j, "verdict", w);
  const auto v = verdict_from_name(verdict);
  if (!v) throw std::invalid_argument("loops.json: candidate.verdict '" + verdict + "' is not a verdict");
  r.verdict = *v;

  LoopSignals& s = r.signals;
  const json& reg = field(j, "registration", w);
  const std::string wr = w + ".registration";
  s.status = status_from(text(reg, "status", wr), w);
  s.iterations = static_cast<int>(number(reg, "iterations", wr));
  s.source_points = static_cast<int>(number(reg, "source_points", wr));
  s.target_points = static_cast<int>(number(reg, "target_points", wr));
  s.correspondences = static_cast<int>(number(reg, "correspondences", wr));
  s.inliers = static_cast<int>(number(reg, "inliers", wr));
  const json& sig = field(j, "signals", w);
  const std::string ws = w + ".signals";
  s.inlier_ratio = number(sig, "inlier_ratio", ws);
  s.target_overlap = number(sig, "target_overlap", ws);
  s.inlier_rmse_m = number(sig, "inlier_rmse_m", ws);
  s.fitness_sum_m2 = number(sig, "fitness_sum_m2", ws);
  s.fitness_mean_m2 = number(sig, "fitness_mean_m2", ws);
  const json& passes = field(sig, "paper_test_passes", ws);
  if (!passes.is_boolean()) throw std::invalid_argument("loops.json: " + ws + ".paper_test_passes is not a boolean");
  s.paper_test_passes = passes.get<bool>();
  s.min_eigenvalue = number(sig, "min_eigenvalue", ws);
  s.min_eigenvalue_per_correspondence = number(sig, "min_eigenvalue_per_correspondence", ws);
  s.initial_to_registered = difference_from(sig, "initial_to_registered", ws);
  s.odometry_correction = difference_from(sig, "odometry_correction", ws);
  const PoseDifference bound = difference_from(sig, "odometry_bound", ws);
  s.odometry_bound = {bound.translation_m, bound.rotation_rad};
  const json& surf = field(sig, "surface", ws);
  const std::string wf = ws + ".surface";
  s.surface.matched = static_cast<int>(number(surf, "matched", wf));
  s.surface.plane_rmse_m = number(surf, "plane_rmse_m", wf);
  s.surface.wall_points_newer = static_cast<int>(number(surf, "wall_points_newer", wf));
  s.surface.wall_inliers_newer = static_cast<int>(number(surf, "wall_inliers_newer", wf));
  s.surface.wall_points_older = static_cast<int>(number(surf, "wall_points_older", wf));
  s.surface.wall_inliers_older = static_cast<int>(number(surf, "wall_inliers_older", wf));
  s.surface.wall_overlap_newer = number(surf, "wall_overlap_newer", wf);
  s.surface.wall_overlap_older = number(surf, "wall_overlap_older", wf);
  const json& amb = field(sig, "ambiguity", ws);
  const std::string wa = ws + ".ambiguity";
  const json& tested = field(amb, "tested", wa);
  const json& ambiguous = field(amb, "ambiguous", wa);
  if (!tested.is_boolean() || !ambiguous.is_boolean())
    throw std::invalid_argument("loops.json: " + wa + ".tested and .ambiguous must be booleans");
  s.ambiguity.tested = tested.get<bool>();
  s.ambiguity.ambiguous = ambiguous.get<bool>();
  s.ambiguity.starts = static_cast<int>(number(amb, "starts", wa));
  s.ambiguity.distinct = static_cast<int>(number(amb, "distinct", wa));
  s.ambiguity.best_alternative_inlier_share = number(amb, "best_alternative_inlier_share", wa);
  const PoseDifference alt = difference_from(amb, "best_alternative", wa);
  s.ambiguity.best_alternative_translation_m = alt.translation_m;
  s.ambiguity.best_alternative_rotation_rad = alt.rotation_rad;

  if (r.accepted()) {
    const std::vector<double> info = numbers(j, "information", 36, w);
    for (int row = 0; row < 6; ++row)
      for (int col = 0; col < 6; ++col) r.information(row, col) = info[static_cast<std::size_t>(row * 6 + col)];
  }
  return r;
}

json loops_document(std::span<const LoopResult> results, const VerifierParams& p) {
  json doc;
  doc["format"] = "armap-loops";
  doc["version"] = 1;
  doc["params"] = {{"min_inlier_ratio", p.min_inlier_ratio},
                   {"min_target_overlap", p.min_target_overlap},
                   {"min_wall_overlap", p.min_wall_overlap},
                   {"max_plane_rmse_m", p.max_plane_rmse_m},
                   {"min_eigenvalue_per_correspondence", p.min_eigenvalue_per_correspondence},
                   {"check_odometry", p.check_odometry},
                   {"drift", {{"translation_floor_m", p.drift.translation_floor_m},
                              {"translation_per_m", p.drift.translation_per_m},
                              {"rotation_floor_deg", p.drift.rotation_floor_rad * 180.0 / std::numbers::pi},
                              {"rotation_deg_per_m", p.drift.rotation_per_m * 180.0 / std::numbers::pi}}},
                   {"ambiguity", {{"enabled", p.ambiguity.enabled},
                                  {"shift_m", p.ambiguity.shift_m},
                                  {"yaw_deg", p.ambiguity.yaw_rad * 180.0 / std::numbers::pi},
                                  {"min_inlier_share", p.ambiguity.min_inlier_share}}},
                   {"information_scale", p.information_scale}};
  std::map<std::string, int> counts;
  int accepted = 0;
  json list = json::array();
  for (const LoopResult& r : results) {
    ++counts[std::string(verdict_name(r.verdict))];
    accepted += r.accepted() ? 1 : 0;
    list.push_back(to_json(r));
  }
  doc["counts"] = {{"candidates", results.size()}, {"accepted", accepted}, {"by_verdict", counts}};
  doc["candidates"] = list;
  return doc;
}

std::string loops_json_text(std::span<const LoopResult> results, const VerifierParams& params) {
  return loops_document(results, params).dump(2) + "\n";
}

}  // namespace armap::loop
