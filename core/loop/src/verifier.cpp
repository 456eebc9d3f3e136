#include "armap/loop/verifier.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace armap::loop {
namespace {

constexpr std::array<std::pair<Verdict, std::string_view>, 9> kNames{{
    {Verdict::kAccepted, "accepted"},
    {Verdict::kRegistrationFailed, "registration_failed"},
    {Verdict::kLowOverlap, "low_overlap"},
    {Verdict::kLowWallOverlap, "low_wall_overlap"},
    {Verdict::kHighRmse, "high_rmse"},
    {Verdict::kWeakConstraint, "weak_constraint"},
    {Verdict::kOdometryInconsistent, "odometry_inconsistent"},
    {Verdict::kAmbiguous, "ambiguous"},
    {Verdict::kPairwiseInconsistent, "pairwise_inconsistent"},
}};

void check_share(double v, const char* name) {
  if (!std::isfinite(v) || v < 0 || v > 1) throw std::invalid_argument(std::string("loop verifier: ") + name + " must be in [0, 1]");
}
void check_positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0) throw std::invalid_argument(std::string("loop verifier: ") + name + " must be finite and > 0");
}

const VerifierParams& validated(const VerifierParams& p) {
  check_share(p.min_inlier_ratio, "min_inlier_ratio");
  check_share(p.min_target_overlap, "min_target_overlap");
  check_share(p.min_wall_overlap, "min_wall_overlap");
  check_positive(p.max_plane_rmse_m, "max_plane_rmse_m");
  validate(p.surface);
  if (!std::isfinite(p.min_eigenvalue_per_correspondence) || p.min_eigenvalue_per_correspondence < 0)
    throw std::invalid_argument("loop verifier: min_eigenvalue_per_correspondence must be finite and >= 0");
  check_positive(p.information_scale, "information_scale");
  check_positive(p.paper_fitness_m2, "paper_fitness_m2");
  validate(p.drift);
  validate(p.ambiguity);
  return p;
}

}  // namespace

std::string_view verdict_name(Verdict v) {
  for (const auto& [verdict, name] : kNames)
    if (verdict == v) return name;
  return "unknown";
}

std::optional<Verdict> verdict_from_name(std::string_view name) {
  for (const auto& [verdict, n] : kNames)
    if (n == name) return verdict;
  return std::nullopt;
}

LoopVerifier::LoopVerifier(const VerifierParams& params) : params_(validated(params)), gicp_(params.gicp) {}

LoopResult LoopVerifier::verify(const gicp::PreparedCloud& older, const gicp::PreparedCloud& newer,
                                const LoopCandidate& candidate) {
  LoopResult out;
  out.candidate = candidate;
  const gicp::GicpResult r = gicp_.align(older, newer, candidate.T_older_newer_initial);
  out.T_older_newer = r.T_target_source;

  LoopSignals& s = out.signals;
  s.status = r.status;
  s.iterations = r.iterations;
  s.source_points = r.source_points;
  s.target_points = r.target_points;
  s.correspondences = r.correspondences;
  s.inliers = r.inliers;
  s.inlier_ratio = r.inlier_ratio;
  s.target_overlap = r.target_overlap;
  s.inlier_rmse_m = r.inlier_rmse_m;
  s.fitness_sum_m2 = r.fitness_sum_m2;
  s.fitness_mean_m2 = r.fitness_mean_m2;
  s.paper_test_passes = r.fitness_count > 0 && r.fitness_mean_m2 < params_.paper_fitness_m2;
  s.min_eigenvalue = r.min_eigenvalue;
  s.min_eigenvalue_per_correspondence = r.correspondences > 0 ? r.min_eigenvalue / r.correspondences : 0.0;
  s.initial_to_registered = pose_difference(candidate.T_older_newer_initial, r.T_target_source);
  s.odometry_correction = pose_difference(candidate.T_older_newer_odometry, r.T_target_source);
  s.odometry_bound = drift_bound(params_.drift, candidate.path_between_m);
  if (r.converged) s.surface = surface_agreement(older, newer, r.T_target_source, params_.surface);

  // Cheapest and most basic first; the ambiguity restarts last, only for what passed the rest.
  if (!r.converged) {
    out.verdict = Verdict::kRegistrationFailed;
  } else if (s.inlier_ratio < params_.min_inlier_ratio || s.target_overlap < params_.min_target_overlap) {
    out.verdict = Verdict::kLowOverlap;
  } else if (s.surface.wall_overlap() < params_.min_wall_overlap) {
    out.verdict = Verdict::kLowWallOverlap;
  } else if (s.surface.plane_rmse_m > params_.max_plane_rmse_m) {
    out.verdict = Verdict::kHighRmse;
  } else if (s.min_eigenvalue_per_correspondence < params_.min_eigenvalue_per_correspondence) {
    out.verdict = Verdict::kWeakConstraint;
  } else if (params_.check_odometry && !within(s.odometry_correction, s.odometry_bound)) {
    out.verdict = Verdict::kOdometryInconsistent;
  } else {
    s.ambiguity = test_ambiguity(older, newer, r, s.surface, params_.gicp, params_.ambiguity, params_.surface,
                                 params_.check_odometry ? std::optional<DriftBound>(s.odometry_bound) : std::nullopt);
    out.verdict = s.ambiguity.ambiguous ? Verdict::kAmbiguous : Verdict::kAccepted;
  }
  if (out.accepted()) out.information = params_.information_scale * r.information;
  return out;
}

}  // namespace armap::loop
