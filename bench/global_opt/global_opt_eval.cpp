// global_opt_eval BUNDLE [ODOM_DIR] [--no-mount-calibration] [--loops truth|gicp] [--outer N]
//                 [--outer-sweep] [--weight W] [--out DIR]
//
// Without ODOM_DIR the odometry runs here on the bundle (armap-odom's defaults; with
// --no-mount-calibration the rig's nominal mount stays), so nothing is written but --out.
// The paper's figure 7 on one simulated walk: the ATE of every sweep's pose against
// BUNDLE/ground_truth/trajectory.tum (SE(3)-aligned) for odometry only, the pose graph only,
// + point-to-plane, + mount estimation, with the time of each stage, and the tilted lidar's mount
// (relative to the horizontal one) against ground_truth/extrinsics.yaml before and after.
//
// Loop edges: the loop verifier (core/loop) is not part of this bench. --loops gicp (default)
// registers every find_loop_candidates pair with core/gicp from the odometry's relative pose and
// keeps those that converge with an inlier ratio >= 0.6, a stand-in, not the verifier; --loops
// truth takes the same candidates with the ground truth's relative pose. Both get the fixed
// information of kLoopSigma* (README: "Loop edges in the bench").
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "armap/bundle/bundle_reader.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/eval/association.hpp"
#include "armap/eval/ate.hpp"
#include "armap/gicp/gicp.hpp"
#include "armap/gicp/prepared_cloud.hpp"
#include "armap/global_opt/global_optimizer.hpp"
#include "armap/global_opt/mount_report.hpp"
#include "armap/submap/loop_candidates.hpp"
#include "armap/submap/submap_builder.hpp"
#include "odometry_run.hpp"

namespace fs = std::filesystem;
using namespace armap;
using namespace armap::global_opt;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kLoopSigmaM = 0.02, kLoopSigmaRad = 0.2 / kDeg;

Pose3d pose_at(const std::vector<eval::StampedPose>& ref, double t_s) {
  std::size_t lo = 0, hi = ref.size() - 1;
  if (t_s <= ref[lo].t_s) return ref[lo].pose;
  if (t_s >= ref[hi].t_s) return ref[hi].pose;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (ref[mid].t_s <= t_s ? lo : hi) = mid;
  }
  return interpolate(ref[lo].pose, ref[hi].pose, (t_s - ref[lo].t_s) / (ref[hi].t_s - ref[lo].t_s));
}

// ATE of base (the IMU frame, as the ground truth is); with a lidar's mounts (used, true), of that
// lidar's frame instead: what is left once the lidar's own mount against the IMU is taken out.
double ate_cm(const std::vector<ScanPose>& poses, const std::vector<eval::StampedPose>& ref_base,
              const Pose3d& T_base_lidar_used = {}, const Pose3d& T_base_lidar_true = {}) {
  std::vector<eval::StampedPose> ref;
  for (const auto& r : ref_base) ref.push_back({r.t_s, r.pose * T_base_lidar_true});
  std::vector<eval::StampedPose> est;
  for (const ScanPose& p : poses) est.push_back({tst_to_seconds(p.stamp_tst_us), p.T_map_base * T_base_lidar_used});
  std::sort(est.begin(), est.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
  const auto pairs = eval::associate(est, ref);
  return eval::compute_ate(pairs).translation_m.rmse * 100.0;
}

struct MountError {
  Eigen::Vector3d translation_mm, rotation_deg;  // of the relative mount lidar0 -> lidar1, against the truth
};
MountError relative_mount_error(const Pose3d& T_base_l0, const Pose3d& T_base_l1, const config::RigConfig& truth) {
  const Pose3d est = T_base_l0.inverse() * T_base_l1;
  const Pose3d ref = truth.lidars[0].T_base_lidar.inverse() * truth.lidars[1].T_base_lidar;
  const Pose3d e = ref.inverse() * est;
  return {e.translation() * 1e3, so3_log(e.rotation()) * kDeg};
}

void print_mount(const char* what, const MountError& e) {
  std::printf("  %-28s |dt| %.2f mm (%+.2f %+.2f %+.2f), angle %.3f deg (%+.3f %+.3f %+.3f)\n", what,
              e.translation_mm.norm(), e.translation_mm.x(), e.translation_mm.y(), e.translation_mm.z(),
              e.rotation_deg.norm(), e.rotation_deg.x(), e.rotation_deg.y(), e.rotation_deg.z());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: global_opt_eval BUNDLE [ODOM_DIR] [--no-mount-calibration] [--loops truth|gicp] "
                         "[--outer N] [--outer-sweep] [--weight W] [--plane-offset M] [--points N] [--out DIR]\n");
    return 2;
  }
  const std::string bundle_dir = argv[1];
  int first_option = 2;
  std::string odom_dir;
  if (argc > 2 && argv[2][0] != '-') {
    odom_dir = argv[2];
    first_option = 3;
  }
  std::string loops_mode = "gicp", out_dir;
  GlobalOptParams params;
  bool outer_sweep = false, mount_calibration = true;
  for (int i = first_option; i < argc; ++i) {
    const std::string key = argv[i];
    const bool has_value = i + 1 < argc;
    if (key == "--loops" && has_value) {
      loops_mode = argv[++i];
    } else if (key == "--outer" && has_value) {
      params.outer_iterations = std::atoi(argv[++i]);
    } else if (key == "--points" && has_value) {
      params.planes.max_points_per_pair = params.planes.max_points_per_submap = std::strtoul(argv[++i], nullptr, 10);
    } else if (key == "--plane-offset" && has_value) {
      params.planes.max_plane_offset_m = std::atof(argv[++i]);
    } else if (key == "--weight" && has_value) {
      params.pose_weight = std::atof(argv[++i]);
    } else if (key == "--out" && has_value) {
      out_dir = argv[++i];
    } else if (key == "--no-mount-calibration") {
      mount_calibration = false;
    } else if (key == "--outer-sweep") {
      outer_sweep = true;
    } else {
      std::fprintf(stderr, "global_opt_eval: unknown argument %s\n", key.c_str());
      return 2;
    }
  }
  if (loops_mode != "gicp" && loops_mode != "truth") {
    std::fprintf(stderr, "global_opt_eval: --loops is truth or gicp\n");
    return 2;
  }
  try {
    bundle::BundleOpenOptions bo;
    bo.streams = 0;
    const bundle::BundleReader bundle(bundle_dir, bo);
    const config::RigConfig& nominal = bundle.rig();
    const config::RigConfig truth = config::load_rig_config(bundle_dir + "/ground_truth/extrinsics.yaml");
    const auto ref = eval::load_tum_trajectory(bundle_dir + "/ground_truth/trajectory.tum");
    if (nominal.lidars.size() != 2 || truth.lidars.size() != 2) throw std::runtime_error("the rig needs two lidars");

    // Sweeps -> submaps.
    auto t0 = Clock::now();
    submap::SubmapBuilder builder;
    std::vector<submap::Submap> submaps;
    double submap_s = 0;
    std::size_t sweeps = 0;
    const auto sink = [&](const bench::OdometrySweep& s) {
      const auto ts = Clock::now();
      if (auto c = builder.add_scan(s.index, s.stamp_tst_us, s.T_map_base, s.points)) submaps.push_back(std::move(*c));
      submap_s += since(ts);
      ++sweeps;
    };
    const bench::MountState run = odom_dir.empty() ? bench::run_odometry(bundle_dir, mount_calibration, sink)
                                                   : bench::read_odometry_dir(odom_dir, sink);
    if (auto c = builder.finish()) submaps.push_back(std::move(*c));
    const double read_s = since(t0) - submap_s;
    std::vector<Pose3d> odom_poses;
    for (const auto& s : submaps) odom_poses.push_back(s.T_map_submap);

    // Loop edges.
    t0 = Clock::now();
    const auto candidates = submap::find_loop_candidates(submaps);
    std::vector<LoopEdge> loops;
    Matrix6d loop_info = Matrix6d::Zero();
    loop_info.diagonal() << Vector6d::Constant(1.0).head<3>() / (kLoopSigmaRad * kLoopSigmaRad),
        Vector6d::Constant(1.0).head<3>() / (kLoopSigmaM * kLoopSigmaM);
    int wrong = 0;
    std::vector<gicp::PreparedCloud> prepared;
    if (loops_mode == "gicp") {
      for (const auto& s : submaps) prepared.push_back(gicp::preprocess(s.points));
    }
    gicp::Gicp reg;
    for (const auto& c : candidates) {
      const Pose3d gt = pose_at(ref, tst_to_seconds(submaps[c.older].stamp_tst_us)).inverse() *
                        pose_at(ref, tst_to_seconds(submaps[c.newer].stamp_tst_us));
      Pose3d T = gt;
      if (loops_mode == "gicp") {
        const Pose3d prior = submaps[c.older].T_map_submap.inverse() * submaps[c.newer].T_map_submap;
        const gicp::GicpResult r = reg.align(prepared[c.older], prepared[c.newer], prior);
        if (!r.converged || r.inlier_ratio < 0.6) continue;
        T = r.T_target_source;
        const Pose3d e = gt.inverse() * T;
        if (e.translation().norm() > 0.05 || so3_log(e.rotation()).norm() * kDeg > 0.5) ++wrong;
      }
      loops.push_back({c.older, c.newer, T, loop_info});
    }
    const double loops_s = since(t0);
    prepared.clear();

    const auto odometry = odometry_edges(submaps);
    // The mounts the odometry's points are in: lidar 0 nominal, lidar 1 calibrated (or nominal).
    const Pose3d T_l0 = nominal.lidars[0].T_base_lidar;
    const Pose3d T_l1_used = run.correction * nominal.lidars[1].T_base_lidar;

    std::printf("walk %s, odometry %s: %zu sweeps, %zu submaps, %zu candidates, %zu loops (%s%s), mount state '%s'\n",
                bundle_dir.c_str(), odom_dir.empty() ? (mount_calibration ? "in process" : "in process, nominal mounts") : odom_dir.c_str(), sweeps, submaps.size(), candidates.size(),
                loops.size(), loops_mode.c_str(),
                loops_mode == "gicp" ? (", " + std::to_string(wrong) + " off the truth by > 5 cm / 0.5 deg").c_str() : "",
                run.state.c_str());
    std::printf("time: odometry (or reading it) %.2f s, submaps %.2f s, loops %.2f s\n", read_s, submap_s, loops_s);

    struct Stage {
      const char* name;
      bool p2p, mount;
    };
    const Stage stages[] = {{"pose graph only", false, false},
                            {"+ point-to-plane", true, false},
                            {"+ mount", true, true}};
    const Pose3d T_l0_true = truth.lidars[0].T_base_lidar;
    std::printf("| stage | ATE cm | ATE of %s cm | time s | plane terms (last round) |\n|---|---|---|---|---|\n",
                nominal.lidars[0].id.c_str());
    const auto odom_scans = scan_poses(submaps, odom_poses);
    std::printf("| odometry only | %.2f | %.2f | - | - |\n", ate_cm(odom_scans, ref), ate_cm(odom_scans, ref, T_l0, T_l0_true));
    {
      // The floor of anything that moves submaps only: every submap at its true pose, the sweeps
      // inside it where the odometry put them.
      std::vector<Pose3d> truth_poses;
      for (const auto& s : submaps) truth_poses.push_back(pose_at(ref, tst_to_seconds(s.stamp_tst_us)));
      const auto scans = scan_poses(submaps, truth_poses);
      std::printf("| submaps at their true poses | %.2f | %.2f | - | - |\n", ate_cm(scans, ref),
                  ate_cm(scans, ref, T_l0, T_l0_true));
      std::printf("| submaps at their true poses, corrections blended | %.2f | - | - | - |\n",
                  ate_cm(scan_poses_blended(submaps, truth_poses), ref));
    }
    GlobalOptResult last;
    for (const Stage& st : stages) {
      GlobalOptParams p = params;
      p.point_to_plane = st.p2p;
      p.estimate_mount = st.mount;
      p.mount.T_base_lidar = T_l1_used;
      t0 = Clock::now();
      GlobalOptResult r = optimise(submaps, odometry, loops, p);
      const double s = since(t0);
      const auto scans = scan_poses(submaps, r.T_map_submap);
      std::printf("| %s | %.2f | %.2f | %.2f | %zu |\n", st.name, ate_cm(scans, ref), ate_cm(scans, ref, T_l0, T_l0_true), s,
                  r.outer.empty() ? 0 : r.outer.back().plane_terms);
      std::printf("| %s, corrections blended | %.2f | - | - | - |\n", st.name,
                  ate_cm(scan_poses_blended(submaps, r.T_map_submap), ref));
      for (std::size_t k = 0; k < r.outer.size(); ++k) {
        std::printf("    round %zu: %zu terms in %zu pairs, cost %.4g -> %.4g, %d iterations, associate %.2f s, solve %.2f s\n",
                    k + 1, r.outer[k].plane_terms, r.outer[k].pairs, r.outer[k].initial_cost, r.outer[k].final_cost,
                    r.outer[k].solver_iterations, r.outer[k].associate_s, r.outer[k].solve_s);
      }
      last = std::move(r);
    }
    if (last.mount) {
      const MountEstimate& m = *last.mount;
      std::printf("mount of %s relative to %s (covariance %s in %.2f s, %zu terms):\n", nominal.lidars[1].id.c_str(),
                  nominal.lidars[0].id.c_str(), m.covariance_ok ? "ok" : "FAILED", last.covariance_s, m.terms);
      print_mount("nominal (rig) vs truth", relative_mount_error(T_l0, nominal.lidars[1].T_base_lidar, truth));
      print_mount("odometry's vs truth", relative_mount_error(T_l0, T_l1_used, truth));
      print_mount("estimated vs truth", relative_mount_error(T_l0, m.T_base_lidar, truth));
      std::printf("  sigma: rotation %.4f %.4f %.4f deg, translation %.2f %.2f %.2f mm (lidar axes)\n",
                  m.sigma(0) * kDeg, m.sigma(1) * kDeg, m.sigma(2) * kDeg, m.sigma(3) * 1e3, m.sigma(4) * 1e3,
                  m.sigma(5) * 1e3);
      if (!out_dir.empty()) {
        fs::create_directories(out_dir);
        std::ofstream(out_dir + "/mounts.yaml") << mounts_yaml(nominal.lidars[1].id, T_l1_used, m);
        std::ofstream(out_dir + "/rig_fragment.yaml") << mount_rig_fragment(nominal.lidars[1].id, m);
        config::RigConfig corrected = nominal;
        corrected.lidars[1].T_base_lidar = m.T_base_lidar;
        std::ofstream(out_dir + "/rig_corrected.yaml") << config::emit_rig_yaml(corrected);
        std::ofstream tum(out_dir + "/trajectory.tum");
        for (const ScanPose& s : scan_poses(submaps, last.T_map_submap)) {
          const Eigen::Vector3d& t = s.T_map_base.translation();
          const Eigen::Quaterniond& q = s.T_map_base.rotation();
          char line[256];
          std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", tst_to_seconds(s.stamp_tst_us),
                        t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
          tum << line;
        }
      }
    }
    if (outer_sweep) {
      std::printf("outer iterations (+ mount): ");
      for (int k = 1; k <= 5; ++k) {
        GlobalOptParams p = params;
        p.estimate_mount = true;
        p.outer_iterations = k;
        p.mount.T_base_lidar = T_l1_used;
        const GlobalOptResult r = optimise(submaps, odometry, loops, p);
        const MountError e = relative_mount_error(T_l0, r.mount->T_base_lidar, truth);
        std::printf("%d: %.2f cm %.2f mm %.3f deg; ", k, ate_cm(scan_poses(submaps, r.T_map_submap), ref),
                    e.translation_mm.norm(), e.rotation_deg.norm());
        std::fflush(stdout);
      }
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "global_opt_eval: %s\n", e.what());
    return 1;
  }
  return 0;
}
