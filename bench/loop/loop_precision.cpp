// loop_precision BUNDLE ODOM_DIR [--inject-wrong N] [--json FILE] [--no-odometry-check]
//                [--no-ambiguity] [--revisit-overlap R] [--voxel M] [--submaps-cache FILE] [--rows]
//
// Cuts an armap-odom output folder into submaps, takes the loop candidates find_loop_candidates
// finds, adds N deliberately wrong ones (pairs of submaps that are NOT the same place, proposed with
// the newer submap placed at the older one's pose, as a place-recognition front end would: the N
// such pairs that look most alike there), verifies them all with core/loop and scores the verdicts
// against the bundle's ground truth (core/loop/README.md, "Precision and recall"):
//   - truth: the relative pose of two submaps from the true poses at their middle sweeps' stamps;
//   - an accepted loop is wrong when it is more than 0.1 m or 1 deg off the truth;
//   - a true revisit is an odometry candidate whose submaps overlap at the true pose: at least
//     R (0.5) of the newer submap's voxels within 0.2 m of the older's surfaces and the same share
//     of the older's near the newer's (GICP's inlier ratio and target overlap, evaluated at the truth).
// Prints precision, recall, the odometry's drift over the true revisits, the information's
// calibration against the true errors, the time per candidate, and with --rows one row per candidate.
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "armap/eval/association.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/gicp/prepared_cloud.hpp"
#include "armap/io/pcd.hpp"
#include "armap/loop/loops_json.hpp"
#include "armap/loop/pairwise_consistency.hpp"
#include "armap/loop/verifier.hpp"
#include "armap/submap/loop_candidates.hpp"
#include "armap/submap/submap_builder.hpp"
#include "odometry_folder.hpp"

namespace fs = std::filesystem;
using namespace armap;

namespace {

constexpr double kRad2Deg = 180.0 / std::numbers::pi;
constexpr double kWrongTranslationM = 0.1, kWrongRotationDeg = 1.0;

// CPU seconds of this process: the machine is shared, so wall time says more about the other jobs.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double seconds_since(double t0) { return cpu_now() - t0; }

std::vector<submap::Submap> build_submaps(const fs::path& dir) {
  submap::SubmapBuilder builder;
  std::vector<submap::Submap> submaps;
  bench::for_each_odometry_scan(dir, [&](const bench::OdometryFolderScan& s) {
    if (auto closed = builder.add_scan(s.index, s.stamp_tst_us, s.T_map_base, bench::xyz_scan(*s.cloud)))
      submaps.push_back(std::move(*closed));
  });
  if (auto last = builder.finish()) submaps.push_back(std::move(*last));
  return submaps;
}

// The submaps of a walk in a small binary file (what this bench reads of them: index, stamp,
// pose, path position, voxel points), so the odometry's scans (1.5-2.6 GB a walk) need not be kept
// to run the bench again. Native byte order: a cache of this machine, not an exchange format.
constexpr char kCacheMagic[8] = {'A', 'R', 'L', 'O', 'O', 'P', 'S', '1'};

void write_cache(const fs::path& path, const std::vector<submap::Submap>& submaps) {
  std::ofstream out(path, std::ios::binary);
  out.write(kCacheMagic, sizeof kCacheMagic);
  const std::uint64_t n = submaps.size();
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  for (const auto& s : submaps) {
    const std::uint64_t index = s.index, points = s.points.size();
    const std::int64_t stamp = s.stamp_tst_us;
    const double pose[8] = {s.T_map_submap.translation().x(), s.T_map_submap.translation().y(),
                            s.T_map_submap.translation().z(), s.T_map_submap.rotation().x(),
                            s.T_map_submap.rotation().y(),    s.T_map_submap.rotation().z(),
                            s.T_map_submap.rotation().w(),    s.path_m};
    out.write(reinterpret_cast<const char*>(&index), sizeof index);
    out.write(reinterpret_cast<const char*>(&stamp), sizeof stamp);
    out.write(reinterpret_cast<const char*>(pose), sizeof pose);
    out.write(reinterpret_cast<const char*>(&points), sizeof points);
    out.write(reinterpret_cast<const char*>(s.points.data()), static_cast<std::streamsize>(points * sizeof(Eigen::Vector3f)));
  }
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::vector<submap::Submap> read_cache(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kCacheMagic, sizeof magic) != 0)
    throw std::runtime_error(path.string() + " is not a loop_precision submap cache");
  std::uint64_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  std::vector<submap::Submap> submaps;
  for (std::uint64_t k = 0; k < n && in; ++k) {
    submap::Submap s;
    std::uint64_t index = 0, points = 0;
    std::int64_t stamp = 0;
    double pose[8] = {};
    in.read(reinterpret_cast<char*>(&index), sizeof index);
    in.read(reinterpret_cast<char*>(&stamp), sizeof stamp);
    in.read(reinterpret_cast<char*>(pose), sizeof pose);
    in.read(reinterpret_cast<char*>(&points), sizeof points);
    if (!in || points > 100'000'000) throw std::runtime_error(path.string() + ": truncated or corrupt");
    s.index = index;
    s.stamp_tst_us = stamp;
    s.T_map_submap = Pose3d(Eigen::Quaterniond(pose[6], pose[3], pose[4], pose[5]), {pose[0], pose[1], pose[2]});
    s.path_m = pose[7];
    s.points.resize(points);
    in.read(reinterpret_cast<char*>(s.points.data()), static_cast<std::streamsize>(points * sizeof(Eigen::Vector3f)));
    submaps.push_back(std::move(s));
  }
  if (!in || submaps.size() != n) throw std::runtime_error(path.string() + ": truncated");
  return submaps;
}

// Error of an estimate in the information's coordinates: T_est = T_true * (so3_exp(w), v).
gicp::Vector6d right_error(const Pose3d& T_true, const Pose3d& T_est) {
  const Pose3d d = T_true.inverse() * T_est;
  gicp::Vector6d e;
  e.head<3>() = so3_log(d.rotation());
  e.tail<3>() = d.translation();
  return e;
}

struct Truth {
  Pose3d T_older_newer;
  double overlap_newer = 0, overlap_older = 0;  // inlier ratio and target overlap at the truth
  double distance_m = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: loop_precision BUNDLE ODOM_DIR [--inject-wrong N] [--json FILE] [--no-odometry-check] "
                 "[--no-ambiguity] [--revisit-overlap R] [--voxel M] [--submaps-cache FILE] [--rows]\n");
    return 2;
  }
  const fs::path bundle = argv[1], odom = argv[2];
  std::size_t inject = 0;
  std::string json_path;
  bool rows = false;
  double revisit_overlap = 0.5;
  loop::VerifierParams params;
  gicp::PreprocessParams prepare;
  prepare.voxel_size_m = 0.2;  // README "Speed": the voxel the verification is measured and scaled at
  std::string cache_path;
  for (int i = 3; i < argc; ++i) {
    const std::string key = argv[i];
    const bool has_value = i + 1 < argc;
    if (key == "--inject-wrong" && has_value) {
      inject = static_cast<std::size_t>(std::atoi(argv[++i]));
    } else if (key == "--json" && has_value) {
      json_path = argv[++i];
    } else if (key == "--revisit-overlap" && has_value) {
      revisit_overlap = std::atof(argv[++i]);
    } else if (key == "--no-odometry-check") {
      params.check_odometry = false;
    } else if (key == "--no-ambiguity") {
      params.ambiguity.enabled = false;
    } else if (key == "--submaps-cache" && has_value) {
      cache_path = argv[++i];
    } else if (key == "--voxel" && has_value) {
      prepare.voxel_size_m = std::atof(argv[++i]);
    } else if (key == "--rows") {
      rows = true;
    } else {
      std::fprintf(stderr, "loop_precision: unknown or incomplete option '%s'\n", key.c_str());
      return 2;
    }
  }

  try {
    double t0 = cpu_now();
    std::vector<submap::Submap> submaps;
    if (!cache_path.empty() && fs::exists(cache_path)) {
      submaps = read_cache(cache_path);
    } else {
      submaps = build_submaps(odom);
      if (!cache_path.empty()) write_cache(cache_path, submaps);
    }
    const double build_s = seconds_since(t0);
    if (submaps.empty()) {
      std::fprintf(stderr, "loop_precision: no submap in %s (no scans/*.pcd with a pose)\n", odom.c_str());
      return 1;
    }

    // True submap poses at their middle sweeps' stamps.
    const std::vector<eval::StampedPose> truth_traj =
        eval::load_tum_trajectory((bundle / "ground_truth" / "trajectory.tum").string());
    std::vector<eval::StampedPose> middles;
    for (const auto& s : submaps) middles.push_back({tst_to_seconds(s.stamp_tst_us), s.T_map_submap});
    const std::vector<eval::PosePair> pairs = eval::associate(middles, truth_traj, 0.02);
    if (pairs.size() != submaps.size()) {
      std::fprintf(stderr, "loop_precision: ground truth covers %zu of %zu submap stamps\n", pairs.size(),
                   submaps.size());
      return 1;
    }
    std::vector<Pose3d> T_true(submaps.size());
    for (std::size_t k = 0; k < submaps.size(); ++k) T_true[k] = pairs[k].ref;

    t0 = cpu_now();
    std::vector<gicp::PreparedCloud> clouds;
    for (const auto& s : submaps) clouds.push_back(gicp::preprocess(s.points, prepare));
    const double prepare_s = seconds_since(t0);

    gicp::Gicp evaluator(params.gicp);
    auto truth_of = [&](std::size_t older, std::size_t newer) {
      Truth t;
      t.T_older_newer = T_true[older].inverse() * T_true[newer];
      t.distance_m = t.T_older_newer.translation().norm();
      if (t.distance_m < 15.0) {  // beyond, two 3 m submaps share no surface the 0.2 m test would see
        const gicp::GicpResult e = evaluator.evaluate(clouds[older], clouds[newer], t.T_older_newer);
        t.overlap_newer = e.inlier_ratio;
        t.overlap_older = e.target_overlap;
      }
      return t;
    };

    std::vector<loop::LoopCandidate> candidates;
    std::vector<Truth> truths;
    for (const auto& c : submap::find_loop_candidates(submaps)) {
      candidates.push_back(loop::odometry_candidate(submaps[c.older], submaps[c.newer]));
      truths.push_back(truth_of(c.older, c.newer));
    }
    const std::size_t natural = candidates.size();

    // Wrong candidates: pairs that are not the same place (overlap at the truth below 0.1), the newer
    // submap placed at the older's pose; of those, the ones that fit best there (a front end proposes
    // what looks alike). Headings within 45 deg only: the identity guess of a pair facing apart
    // would not register anywhere.
    if (inject > 0) {
      struct Proposal {
        std::size_t older, newer;
        double fit;
        Truth truth;
      };
      std::vector<Proposal> proposals;
      for (std::size_t b = 0; b < submaps.size(); ++b)
        for (std::size_t a = 0; a + 1 < b; ++a) {
          const Pose3d rel = T_true[a].inverse() * T_true[b];
          if (rotation_angle_between(Eigen::Quaterniond::Identity(), rel.rotation()) > 45.0 / kRad2Deg) continue;
          const Truth t = truth_of(a, b);
          if (std::max(t.overlap_newer, t.overlap_older) >= 0.1) continue;
          const gicp::GicpResult e = evaluator.evaluate(clouds[a], clouds[b], Pose3d::identity());
          proposals.push_back({a, b, e.inlier_ratio, t});
        }
      std::stable_sort(proposals.begin(), proposals.end(),
                       [](const Proposal& x, const Proposal& y) { return x.fit > y.fit; });
      for (std::size_t k = 0; k < std::min(inject, proposals.size()); ++k) {
        const Proposal& p = proposals[k];
        candidates.push_back(loop::place_recognition_candidate(submaps[p.older], submaps[p.newer], Pose3d::identity()));
        truths.push_back(p.truth);
      }
    }

    t0 = cpu_now();
    loop::LoopVerifier verifier(params);
    std::vector<loop::LoopResult> results;
    for (const auto& c : candidates) results.push_back(verifier.verify(clouds[c.older], clouds[c.newer], c));
    const double verify_s = seconds_since(t0);
    std::vector<loop::SubmapOdometry> odometry;
    for (const auto& s : submaps) odometry.push_back({s.T_map_submap, s.path_m});
    t0 = cpu_now();
    loop::PairwiseParams pcm;
    pcm.drift = params.drift;
    const loop::PairwiseOutcome outcome = loop::apply_pairwise_consistency(results, odometry, pcm);
    const double pcm_s = seconds_since(t0);

    // Score.
    std::size_t accepted = 0, wrong = 0, revisits = 0, found = 0, injected_accepted = 0, injected_wrong = 0;
    std::vector<double> drift_t_per_m, drift_r_per_m, mahalanobis, accepted_err_mm, accepted_err_deg;
    double worst_drift_t = 0, worst_drift_r = 0;
    if (rows)
      std::printf("%5s %5s %-6s %6s %6s %5s %5s | %5s %5s %5s %6s %6s %6s %6s %5s | %-22s %7s %6s %s\n", "older",
                  "newer", "origin", "path", "true_d", "ovN", "ovO", "inl", "ovl", "wall", "p_rmse", "eig/c", "corr",
                  "bound", "amb", "verdict", "err_mm", "errdeg", "score");
    std::vector<std::string> row_score(results.size());
    for (std::size_t k = 0; k < results.size(); ++k) {
      const loop::LoopResult& r = results[k];
      const Truth& t = truths[k];
      const bool is_natural = k < natural;
      const bool revisit = is_natural && std::min(t.overlap_newer, t.overlap_older) >= revisit_overlap;
      const Pose3d err = t.T_older_newer.inverse() * r.T_older_newer;
      const double err_m = err.translation().norm();
      const double err_deg = rotation_angle_between(Eigen::Quaterniond::Identity(), err.rotation()) * kRad2Deg;
      const bool correct = err_m <= kWrongTranslationM && err_deg <= kWrongRotationDeg;
      std::string score = "-";
      if (revisit) {
        ++revisits;
        const loop::PoseDifference d = loop::pose_difference(r.candidate.T_older_newer_odometry, t.T_older_newer);
        const double path = std::max(r.candidate.path_between_m, 1.0);
        drift_t_per_m.push_back(d.translation_m / path);
        drift_r_per_m.push_back(d.rotation_rad / path);
        worst_drift_t = std::max(worst_drift_t, d.translation_m);
        worst_drift_r = std::max(worst_drift_r, d.rotation_rad);
      }
      if (r.accepted()) {
        ++accepted;
        if (!is_natural) ++injected_accepted;
        if (!correct) {
          ++wrong;
          if (!is_natural) ++injected_wrong;
          score = "WRONG";
        } else {
          score = "ok";
          accepted_err_mm.push_back(err_m * 1e3);
          accepted_err_deg.push_back(err_deg);
          const gicp::Vector6d e = right_error(t.T_older_newer, r.T_older_newer);
          mahalanobis.push_back(e.dot((r.information / params.information_scale) * e));
        }
        if (revisit && correct) ++found;
      } else if (revisit) {
        score = "missed";
      }
      row_score[k] = score;
      if (rows) {
        const auto& s = r.signals;
        std::printf("%5zu %5zu %-6s %6.1f %6.2f %5.2f %5.2f | %5.2f %5.2f %5.2f %6.3f %6.1f %6.3f %6.3f %5.2f | %-22s %7.1f %6.2f %s\n",
                    r.candidate.older, r.candidate.newer, is_natural ? "odom" : "inject", r.candidate.path_between_m,
                    t.distance_m, t.overlap_newer, t.overlap_older, s.inlier_ratio, s.target_overlap,
                    s.surface.wall_overlap(), s.surface.plane_rmse_m,
                    s.min_eigenvalue_per_correspondence, s.odometry_correction.translation_m,
                    s.odometry_bound.translation_m, s.ambiguity.best_alternative_inlier_share,
                    std::string(loop::verdict_name(r.verdict)).c_str(), err_m * 1e3, err_deg, score.c_str());
      }
    }
    std::printf("bundle %s: %zu submaps (built in %.1f s, prepared in %.1f s CPU)\n", bundle.c_str(), submaps.size(),
                build_s, prepare_s);
    std::printf("candidates: %zu from the odometry (%zu true revisits), %zu injected wrong\n", natural, revisits,
                candidates.size() - natural);
    std::printf("verdicts:");
    for (const loop::Verdict v :
         {loop::Verdict::kAccepted, loop::Verdict::kRegistrationFailed, loop::Verdict::kLowOverlap,
          loop::Verdict::kLowWallOverlap, loop::Verdict::kHighRmse, loop::Verdict::kWeakConstraint, loop::Verdict::kOdometryInconsistent,
          loop::Verdict::kAmbiguous, loop::Verdict::kPairwiseInconsistent}) {
      std::size_t n = 0, n_inj = 0;
      for (std::size_t k = 0; k < results.size(); ++k)
        if (results[k].verdict == v) {
          ++n;
          n_inj += k >= natural ? 1 : 0;
        }
      if (n > 0) std::printf(" %s %zu (%zu injected)", std::string(loop::verdict_name(v)).c_str(), n, n_inj);
    }
    std::printf("\n");
    const double precision = accepted > 0 ? static_cast<double>(accepted - wrong) / static_cast<double>(accepted) : 1.0;
    const double recall = revisits > 0 ? static_cast<double>(found) / static_cast<double>(revisits) : 1.0;
    std::printf("accepted %zu, wrong %zu (injected accepted %zu, of them wrong %zu): precision %.3f\n", accepted, wrong,
                injected_accepted, injected_wrong, precision);
    std::printf("true revisits found %zu of %zu: recall %.3f\n", found, revisits, recall);
    std::printf("pairwise consistency: kept %zu, rejected %zu%s (%.3f s)\n", outcome.kept.size(),
                outcome.rejected.size(), outcome.exact ? "" : ", search cut short", pcm_s);
    if (!drift_t_per_m.empty()) {
      std::printf("odometry drift over true revisits: median %.4f / max %.4f m per m walked, worst %.3f m; "
                  "median %.5f / max %.5f deg per m, worst %.3f deg\n",
                  median(drift_t_per_m), *std::max_element(drift_t_per_m.begin(), drift_t_per_m.end()),
                  worst_drift_t, median(drift_r_per_m) * kRad2Deg,
                  *std::max_element(drift_r_per_m.begin(), drift_r_per_m.end()) * kRad2Deg, worst_drift_r * kRad2Deg);
    }
    if (!accepted_err_mm.empty()) {
      std::printf("right loops' error against the truth: median %.1f / max %.1f mm, median %.3f / max %.3f deg\n",
                  median(accepted_err_mm), *std::max_element(accepted_err_mm.begin(), accepted_err_mm.end()),
                  median(accepted_err_deg), *std::max_element(accepted_err_deg.begin(), accepted_err_deg.end()));
    }
    if (!mahalanobis.empty()) {
      std::printf("information: e^T H e of accepted loops against the truth (GICP's H, unscaled): median %.1f, "
                  "max %.1f over %zu; scale for a chi-square(6) median (5.35): %.4f\n",
                  median(mahalanobis), *std::max_element(mahalanobis.begin(), mahalanobis.end()), mahalanobis.size(),
                  5.35 / std::max(median(mahalanobis), 1e-12));
    }
    std::printf("time (CPU): verification %.2f s for %zu candidates (%.1f ms each)\n", verify_s, candidates.size(),
                candidates.empty() ? 0.0 : verify_s * 1e3 / static_cast<double>(candidates.size()));

    if (!json_path.empty()) {
      nlohmann::json doc = loop::loops_document(results, params);
      for (std::size_t k = 0; k < results.size(); ++k) {
        const Truth& t = truths[k];
        doc["candidates"][k]["truth"] = {{"distance_m", t.distance_m},
                                         {"overlap_newer", t.overlap_newer},
                                         {"overlap_older", t.overlap_older},
                                         {"score", row_score[k]}};
      }
      doc["score"] = {{"bundle", bundle.string()}, {"submaps", submaps.size()}, {"odometry_candidates", natural},
                      {"true_revisits", revisits}, {"found", found}, {"injected", candidates.size() - natural},
                      {"accepted", accepted}, {"wrong", wrong}, {"precision", precision}, {"recall", recall},
                      {"verify_s", verify_s}};
      std::ofstream out(json_path);
      out << doc.dump(2) << "\n";
      if (!out) {
        std::fprintf(stderr, "loop_precision: cannot write %s\n", json_path.c_str());
        return 1;
      }
    }
    return wrong == 0 ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "loop_precision: %s\n", e.what());
    return 1;
  }
}
