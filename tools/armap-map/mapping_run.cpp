#include "mapping_run.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <thread>

#include "armap/config/mounts_file.hpp"
#include "armap/global_opt/edges.hpp"
#include "armap/global_opt/imu_mount.hpp"
#include "armap/global_opt/mount_report.hpp"
#include "armap/gicp/prepared_cloud.hpp"
#include "armap/io/colmap_text.hpp"
#include "armap/io/durable_file.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/png.hpp"
#include "armap/loop/candidate.hpp"
#include "armap/loop/loops_json.hpp"
#include "armap/loop/pairwise_consistency.hpp"
#include "armap/mapping/depth_preview.hpp"
#include "armap/mapping/image_poses_file.hpp"
#include "armap/mapping/report_page.hpp"
#include "armap/tools/build_version.hpp"
#include "armap/mapping/lens_depth_maps.hpp"
#include "armap/mesh/depth_map.hpp"
#include "armap/mesh/mesh_raycaster.hpp"
#include "armap/mapping/lens_poses.hpp"
#include "armap/mapping/mount_uncertainty.hpp"
#include "armap/mapping/top_view_picture.hpp"
#include "armap/submap/loop_candidates.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/scan_spool.hpp"
#include "armap/io/tum.hpp"
#include "armap/mapping/ray_origins.hpp"
#include "armap/mapping/scan_poses.hpp"
#include "armap/tools/bundle_odometry.hpp"
#include "map_summary.hpp"
#include "parallel_for.hpp"
#include "sweep_queue.hpp"
#include "worker_pool.hpp"

namespace armap::tools {

namespace {
constexpr const char* kSpoolFile = "sweeps.spool";
// Shares of the progress bar: the odometry is most of a run.
constexpr double kOdometryShare = 0.55, kLoopShare = 0.05, kOptimiseShare = 0.05, kMapShare = 0.3;
constexpr std::uint64_t kLidarGapSweeps = 10;
constexpr double kLoopVoxelM = 0.2;
constexpr std::size_t kQueuedSweeps = 16;  // ~16 MB of sweeps in flight at most
}  // namespace

const char* optimisation_name(Optimisation o) {
  switch (o) {
    case Optimisation::kOdometry: return "odometry";
    case Optimisation::kPoseGraph: return "pose-graph";
    case Optimisation::kPointToPlane: return "point-to-plane";
    case Optimisation::kFull: return "full";
  }
  return "?";
}

MappingRun::MappingRun(MappingOptions options, ProgressReporter& progress)
    : options_(std::move(options)),
      progress_(progress),
      workers_(options_.threads > 0 ? options_.threads : std::max(1u, std::thread::hardware_concurrency())) {
  stable_map::validate(options_.fusion);
  report_.input = options_.bundle;
}

void MappingRun::add_flag(const std::string& flag) {
  for (const std::string& f : report_.flags) {
    if (f == flag) return;
  }
  report_.flags.push_back(flag);
}

void MappingRun::run() {
  std::filesystem::create_directories(options_.out_dir);
  // A folder that held an earlier run: its products go first, so nothing stale passes for this run's.
  for (const char* name : {"map.ply", "map.pcd", "trajectory.tum", "summary.json", "topview.png", "loops.json",
                           "mounts.yaml", "mount_rig_fragment.yaml", "image_poses.json", "mesh.ply", "armap.json",
                           "rig.yaml", "report.html", kSpoolFile}) {
    std::filesystem::remove(out(name));
  }
  std::filesystem::remove_all(out("colmap"));
  std::filesystem::remove_all(out("depth"));
  std::filesystem::remove_all(out("depth_preview"));
  std::filesystem::remove_all(out("images"));
  try {
    odometry_stage();
    if (report_.sweeps == 0) {
      throw std::runtime_error("0 sweeps: no lidar rotation was decoded from " + options_.bundle);
    }
    loop_stage();
    optimise_stage();
    final_poses_ = mapping::scan_poses_from_submaps(submaps_, T_map_submap_, odometry_poses_);
    imu_mount_stage();
    write_mount_files();
    image_stage();
    map_stage();
    write_outputs();
  } catch (...) {
    clock_.stop();
    report_.stages = clock_.stages();
    report_.peak_rss_mb = StageClock::peak_rss_mb();
    if (!options_.keep_spool) std::filesystem::remove(out(kSpoolFile));
    throw;
  }
  if (!options_.keep_spool) std::filesystem::remove(out(kSpoolFile));
}

namespace {
struct SweepForSubmaps {
  std::size_t index = 0;
  TstUs stamp_tst_us = 0;
  Pose3d T_map_base;
  Scan deskewed;
};
// A base-frame correction of one lidar's mount, on that lidar's de-skewed points in base:
// p' = correction * p (the odometry's MountCalibrationResult and global_opt's MountEstimate
// both give theirs in this form).
void move_lidar_points(Scan& scan, std::uint8_t lidar_id, const Pose3d& correction) {
  const Eigen::Matrix3f R = correction.rotation_matrix().cast<float>();
  const Eigen::Vector3f t = correction.translation().cast<float>();
  for (LidarPoint& p : scan.points) {
    if (p.lidar_id != lidar_id) continue;
    const Eigen::Vector3f q = R * Eigen::Vector3f(p.x, p.y, p.z) + t;
    p.x = q.x(), p.y = q.y(), p.z = q.z();
  }
}

// The submap thread stopped on an error: the odometry thread stops too, and the error is rethrown.
struct SubmapThreadStopped {};
}  // namespace

// Two threads: this one decodes and runs the odometry (the long pole, ~12-18 ms a sweep); the
// submap thread writes each de-skewed sweep to the spool and merges it into its submap
// (~4-5 ms a sweep), so the two cores of the backpack computer both work.
void MappingRun::odometry_stage() {
  clock_.start("odometry");
  WorkerPool search_threads(workers_);  // outlives the odometry that holds its runner
  BundleOdometry odometry({options_.bundle, options_.sensors, options_.odometry});
  // The registration's correspondence search on every core: with the submap thread and the loop
  // verification beside it the second core was idle ~60 % of this stage.
  odometry.front_end().odometry().set_range_runner(search_threads.range_runner());
  const config::RigConfig& rig = odometry.input().rig();
  report_.rig_lidars = rig.lidars.size();
  camera_ = rig.camera;
  rig_yaml_ = config::emit_rig_yaml(rig);
  for (const auto& lidar : rig.lidars) lidar_in_base_.push_back(lidar.T_base_lidar.translation());
  io::ScanSpoolWriter spool(out(kSpoolFile));
  SweepQueue<SweepForSubmaps> queue(kQueuedSweeps);
  if (options_.optimisation != Optimisation::kOdometry) {
    incremental_loops_ = std::make_unique<IncrementalLoops>(options_.loops, loop_preprocess());
  }
  std::exception_ptr submap_error;
  std::thread submap_thread([&] {
    try {
      submap::SubmapBuilder builder(options_.submaps);
      while (std::optional<SweepForSubmaps> s = queue.pop()) {
        spool.append(s->index, s->deskewed);
        if (auto closed = builder.add_scan(s->index, s->stamp_tst_us, s->T_map_base, s->deskewed)) {
          submaps_.push_back(std::move(*closed));
          if (incremental_loops_) incremental_loops_->push(submaps_.back());
        }
      }
      if (auto last_submap = builder.finish()) {
        submaps_.push_back(std::move(*last_submap));
        if (incremental_loops_) incremental_loops_->push(submaps_.back());
      }
      spool.close();
    } catch (...) {
      submap_error = std::current_exception();
      queue.stop();
    }
  });
  bool have_last = false;
  Pose3d last;
  std::uint64_t gap = 0;
  // The odometry calibrates the tilted lidar's mount in its first seconds and de-skews the sweeps
  // after its decision with the corrected mount, those before with the rig's: the sweeps are held
  // until the decision and then given the same mount, so every submap and the spool agree on one
  // mount, the one the global optimisation then refines (~20 s of sweeps, ~1 MB each, at most
  // give_up_s).
  const odometry::LidarOdometry& lio = odometry.front_end().odometry();
  std::vector<SweepForSubmaps> held;
  auto release_held = [&] {
    const odometry::MountCalibrationResult& mc = lio.mount_calibration();
    if (mc.state == odometry::MountCalibrationState::kCalibrated) {
      for (SweepForSubmaps& h : held) move_lidar_points(h.deskewed, kTiltedLidar, mc.correction);
    }
    for (SweepForSubmaps& h : held) {
      if (!queue.push(std::move(h))) throw SubmapThreadStopped{};
    }
    held.clear();
  };
  const std::size_t lidars_used = std::min<std::size_t>(
      rig.lidars.size(), static_cast<std::size_t>(std::popcount(odometry.params().lidar_mask)));
  try {
    odometry.run(
        [&](odometry::OdometryResult& r) {
          const std::size_t n = stamps_.size();
          if (n > 0 && r.stamp_tst_us <= stamps_.back()) return;  // never seen: the front end orders sweeps
          stamps_.push_back(r.stamp_tst_us);
          odometry_poses_.push_back(r.T_map_base);
          if (have_last) report_.path_m += (r.T_map_base.translation() - last.translation()).norm();
          last = r.T_map_base;
          have_last = true;
          switch (r.health) {
            case odometry::Health::kTracking: ++report_.tracking; break;
            case odometry::Health::kDegraded: ++report_.degraded; break;
            case odometry::Health::kLost: ++report_.lost; break;
          }
          if (static_cast<std::size_t>(r.lidars) < lidars_used) {
            ++report_.sweeps_missing_a_lidar;
            report_.longest_lidar_gap = std::max(report_.longest_lidar_gap, ++gap);
          } else {
            gap = 0;
          }
          SweepForSubmaps sweep{n, r.stamp_tst_us, r.T_map_base, std::move(r.deskewed)};
          if (lio.mount_calibration().state == odometry::MountCalibrationState::kCollecting) {
            held.push_back(std::move(sweep));
            report_.held_sweeps = std::max(report_.held_sweeps, held.size());
          } else if (!held.empty()) {
            held.push_back(std::move(sweep));  // de-skewed with the rig's mount too: the decision came after
            release_held();
          } else if (!queue.push(std::move(sweep))) {
            throw SubmapThreadStopped{};
          }
        },
        [&](double fraction) {
          char detail[96];
          std::snprintf(detail, sizeof detail, "%" PRIu64 " lost", report_.lost);
          progress_.update(kOdometryShare * fraction, "odometry", static_cast<double>(stamps_.size()), "sweeps",
                           detail);
        },
        InputObservers{[&](const ImuSample& s) {
                         if (options_.imu_mount) imu_.push_back(s);
                       },
                       [&](const CaptureEvent& c) { captures_.push_back(c); }});
    release_held();  // never decided (a short walk): the rig's mount throughout
  } catch (const SubmapThreadStopped&) {
    // submap_error holds why.
  } catch (...) {
    queue.stop();
    submap_thread.join();
    throw;
  }
  queue.close();
  submap_thread.join();
  if (submap_error) std::rethrow_exception(submap_error);
  const odometry::MountCalibrationResult& mc = lio.mount_calibration();
  report_.mount_calibration_online = odometry::to_string(mc.state);
  report_.online_mount_correction = mc.correction;
  if (!rig.lidars.empty()) {
    reference_lidar_id_ = rig.lidars[kReferenceLidar].id;
    T_base_reference_ = rig.lidars[kReferenceLidar].T_base_lidar;
  }
  if (rig.lidars.size() > 1) {
    report_.mount_lidar_id = rig.lidars[kTiltedLidar].id;
    T_base_tilted_used_ = (mc.state == odometry::MountCalibrationState::kCalibrated ? mc.correction : Pose3d{}) *
                          rig.lidars[kTiltedLidar].T_base_lidar;
    lidar_in_base_[kTiltedLidar] = T_base_tilted_used_.translation();
  }
  report_.spool_bytes = spool.bytes();
  report_.sweeps = stamps_.size();
  report_.submaps = submaps_.size();
  if (stamps_.size() > 1) report_.duration_s = 1e-6 * static_cast<double>(stamps_.back() - stamps_.front());
  if (const std::string w = odometry.input().clock_warning(); !w.empty()) report_.notices.push_back(w);
  for (const std::string& n : odometry.input().input_notices()) report_.notices.push_back(n);
  if (!odometry.params().use_imu || odometry.front_end().counters().imu_in == 0) add_flag("no_imu");
  // A sweep at either end of the walk may hold one lidar only; a second of them is a lidar gone.
  if (report_.longest_lidar_gap >= kLidarGapSweeps) add_flag("lidar_gap");
  if (report_.lost > 0) add_flag("odometry_lost");
  if (!report_.notices.empty()) add_flag("input_notices");
}

gicp::PreprocessParams MappingRun::loop_preprocess() {
  gicp::PreprocessParams preprocess;
  preprocess.voxel_size_m = kLoopVoxelM;
  return preprocess;
}

void MappingRun::loop_stage() {
  clock_.start("loops");
  report_.optimisation = optimisation_name(options_.optimisation);
  if (options_.optimisation == Optimisation::kOdometry) return;
  const std::vector<submap::LoopCandidate> pairs = submap::find_loop_candidates(submaps_);
  report_.loop_candidates = pairs.size();
  loops_.assign(pairs.size(), loop::LoopResult{});
  // Most candidates were verified while the odometry ran (IncrementalLoops): the same pairs in the
  // same order, so their results are taken as they are.
  std::vector<std::size_t> todo;
  const std::vector<submap::LoopCandidate>* early = nullptr;
  if (incremental_loops_) {
    incremental_loops_->finish();
    early = &incremental_loops_->candidates();
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (early != nullptr && k < early->size() && (*early)[k].older == pairs[k].older &&
        (*early)[k].newer == pairs[k].newer) {
      loops_[k] = std::move(incremental_loops_->results()[k]);
    } else {
      todo.push_back(k);
    }
  }
  incremental_loops_.reset();
  // The rest (none when the odometry stage handed every submap over), on every core: each submap a
  // candidate needs prepared for GICP once, then every candidate verified, each in its own slot (the
  // same loops.json on one thread or two). At 0.2 m voxels: the verification's thresholds and its
  // information scale were measured there (core/loop/README.md "Speed"), at a third of the cost of
  // 0.1 m.
  std::vector<std::size_t> needed;
  for (const std::size_t k : todo) needed.insert(needed.end(), {pairs[k].older, pairs[k].newer});
  std::sort(needed.begin(), needed.end());
  needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
  std::vector<std::optional<gicp::PreparedCloud>> prepared(submaps_.size());
  parallel_for(needed.size(), workers_, [&](std::size_t k, unsigned) {
    prepared[needed[k]] = gicp::preprocess(submaps_[needed[k]].points, loop_preprocess());
  });
  std::vector<loop::LoopVerifier> verifiers(std::max(1u, workers_), loop::LoopVerifier(options_.loops));
  std::atomic<std::size_t> done{0};
  parallel_for(todo.size(), workers_, [&](std::size_t t, unsigned worker) {
    const std::size_t k = todo[t];
    const submap::Submap& older = submaps_[pairs[k].older];
    const submap::Submap& newer = submaps_[pairs[k].newer];
    loops_[k] = verifiers[worker].verify(*prepared[older.index], *prepared[newer.index],
                                         loop::odometry_candidate(older, newer));
    const std::size_t n = ++done;
    if (worker == 0) {  // the progress display is the calling thread's alone
      progress_.update(kOdometryShare + kLoopShare * static_cast<double>(n) / static_cast<double>(todo.size()),
                       "loops", static_cast<double>(n), "candidates");
    }
  });
  std::vector<loop::SubmapOdometry> odometry;
  for (const submap::Submap& s : submaps_) odometry.push_back({s.T_map_submap, s.path_m});
  loop::apply_pairwise_consistency(loops_, odometry);
  std::map<std::string, std::size_t> verdicts;
  for (const loop::LoopResult& r : loops_) {
    ++verdicts[std::string(loop::verdict_name(r.verdict))];
    report_.loops_accepted += r.accepted() ? 1 : 0;
  }
  report_.loop_verdicts.assign(verdicts.begin(), verdicts.end());
  // Each candidate also carries its submaps' middle stamps, so that an evaluator can look up the
  // true relative pose (armap-eval BUNDLE DIR: a loop's precision against ground truth).
  nlohmann::json document = loop::loops_document(loops_, options_.loops);
  for (std::size_t k = 0; k < loops_.size(); ++k) {
    document["candidates"][k]["older_stamp_s"] = tst_to_seconds(submaps_[loops_[k].candidate.older].stamp_tst_us);
    document["candidates"][k]["newer_stamp_s"] = tst_to_seconds(submaps_[loops_[k].candidate.newer].stamp_tst_us);
  }
  io::write_file_durably(out("loops.json"), document.dump(2) + "\n");
  report_.outputs.push_back("loops.json");
  if (report_.loops_accepted == 0) add_flag("no_loop");
}

void MappingRun::optimise_stage() {
  clock_.start("optimise");
  T_map_submap_.clear();
  for (const submap::Submap& s : submaps_) T_map_submap_.push_back(s.T_map_submap);
  if (options_.optimisation == Optimisation::kOdometry) return;
  std::vector<global_opt::LoopEdge> edges;
  for (const loop::LoopResult& r : loops_) {
    if (r.accepted()) edges.push_back({r.candidate.older, r.candidate.newer, r.T_older_newer, r.information});
  }
  global_opt::GlobalOptParams params = options_.global;
  params.point_to_plane = options_.optimisation >= Optimisation::kPointToPlane;
  params.estimate_mount = options_.optimisation == Optimisation::kFull && !report_.mount_lidar_id.empty();
  if (params.estimate_mount) {
    params.mount.lidar_id = kTiltedLidar;
    params.mount.reference_lidar_id = kReferenceLidar;
    params.mount.T_base_lidar = T_base_tilted_used_;
  }
  const global_opt::GlobalOptResult result =
      global_opt::optimise(submaps_, global_opt::odometry_edges(submaps_, options_.odometry_edges), edges, params);
  // Without a loop there is nothing global to close: the consecutive point-to-plane terms only
  // re-register what the odometry registered, and on both loop-free walks measured they made the
  // poses worse (campus seed 1, 180 s: odometry 1.05 cm ATE, + point-to-plane 1.60, + mount 2.22;
  // outdoor seed 1, 120 s: 0.73 -> 1.03 cm). The odometry's poses stay; the mount estimate
  // (sub-millimetre on both) is still used.
  if (!edges.empty()) T_map_submap_ = result.T_map_submap;
  progress_.update(kOdometryShare + kLoopShare + kOptimiseShare, "optimise", static_cast<double>(edges.size()), "loops");
  report_.pose_graph = result.pose_graph;
  report_.point_to_plane = result.outer;
  if (result.mount) {
    report_.mount = result.mount;
    if (!result.mount->covariance_ok) add_flag("mount_uncertainty_unknown");
  }
}

// The horizontal lidar's rig mount defines the trajectory's base frame; the IMU says where its own
// frame (the rig's base) really is (core/global_opt/imu_mount.hpp). Applied when it stays within
// three times the prior of the rig's mounting tolerance: farther, the IMU's signals or their
// stamps are suspect and the rig file's mount is kept (flag imu_mount_rejected).
void MappingRun::imu_mount_stage() {
  clock_.start("imu_mount");
  if (!options_.imu_mount) {
    report_.imu_mount_why = "turned off (--no-imu-mount)";
    return;
  }
  if (imu_.empty()) {
    report_.imu_mount_why = "no IMU samples";
    return;
  }
  std::string why;
  report_.imu_mount = global_opt::estimate_imu_mount(stamps_, final_poses_, imu_, options_.imu_mount_params, &why);
  imu_.clear();
  imu_.shrink_to_fit();
  if (!report_.imu_mount) {
    report_.imu_mount_why = why;
    add_flag("imu_mount_not_estimated");
    return;
  }
  const global_opt::ImuMountParams& p = options_.imu_mount_params;
  const Pose3d& C = report_.imu_mount->correction;
  const double angle = so3_log(C.rotation()).norm();
  if (C.translation().norm() > 3.0 * p.prior_translation_sigma_m || angle > 3.0 * p.prior_rotation_sigma_rad) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "the estimate (%.1f mm, %.2f deg) is beyond 3 sigma of the mounting tolerance: the rig's mount is kept",
                  1e3 * C.translation().norm(), angle * 180.0 / std::numbers::pi);
    report_.imu_mount_why = buf;
    add_flag("imu_mount_rejected");
    return;
  }
  base_correction_ = C;
  report_.imu_mount_applied = true;
}

// mounts.yaml and the rig-file fragment: the horizontal lidar against the IMU (when estimated) and
// the tilted lidar against the horizontal one, both in the IMU's base frame.
void MappingRun::write_mount_files() {
  if (reference_lidar_id_.empty() || (!report_.mount && !report_.imu_mount_applied)) return;
  const Pose3d C_inv = base_correction_.inverse();
  config::MountEstimate reference;
  reference.id = reference_lidar_id_;
  reference.T_base_lidar = C_inv * T_base_reference_;
  if (report_.imu_mount_applied) {
    // Small angles about a level mount: the rig file's roll / pitch / yaw sigma are the
    // correction's rotation sigma; its translation sigma adds the rotation's lever on the mount.
    const global_opt::ImuMountEstimate& m = *report_.imu_mount;
    std::array<double, 3> st{}, sr{};
    const Eigen::Vector3d lever = T_base_reference_.translation();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(k);
      const double from_rotation = (m.sigma_rotation_rad.cwiseProduct(axis.cross(lever).cwiseAbs())).norm();
      st[static_cast<std::size_t>(k)] = std::hypot(m.sigma_translation_m(k), from_rotation);
      sr[static_cast<std::size_t>(k)] = m.sigma_rotation_rad(k) * 180.0 / std::numbers::pi;
    }
    reference.sigma_translation_m = st;
    reference.sigma_rpy_deg = sr;
  }
  std::vector<config::MountEstimate> mounts = {reference};
  std::vector<std::pair<std::string, Pose3d>> fragment;
  if (report_.imu_mount_applied) fragment.emplace_back(reference.id, reference.T_base_lidar);
  if (report_.mount) {
    config::MountEstimate tilted = mapping::mount_in_rig_terms(report_.mount_lidar_id, *report_.mount);
    tilted.T_base_lidar = C_inv * tilted.T_base_lidar;  // its sigma: against the horizontal lidar
    mounts.push_back(tilted);
    fragment.emplace_back(tilted.id, tilted.T_base_lidar);
  }
  io::write_file_durably(out("mounts.yaml"), config::emit_mounts_yaml(mounts));
  io::write_file_durably(out("mount_rig_fragment.yaml"),
                         global_opt::mount_rig_fragment(fragment, report_.imu_mount_applied
                                                                      ? "mapping (IMU against the horizontal lidar, tilted lidar against it)"
                                                                      : "global optimisation"));
  report_.outputs.push_back("mounts.yaml");
  report_.outputs.push_back("mount_rig_fragment.yaml");
}

// Every sweep's pose with the IMU as its base (the identity correction when none was applied): what
// trajectory.tum, the top view and the lens poses give; the map and its rays keep final_poses_.
std::vector<Pose3d> MappingRun::poses_in_imu_frame() const {
  std::vector<Pose3d> poses;
  poses.reserve(final_poses_.size());
  for (const Pose3d& T : final_poses_) poses.push_back(T * base_correction_);
  return poses;
}

// The lens poses of every capture, on the trajectory in the IMU's frame (the frame the rig's lens
// mounts are given in). A bundle without captures writes none.
void MappingRun::image_stage() {
  clock_.start("images");
  report_.captures = captures_.size();
  if (captures_.empty()) {
    report_.images_why = "the bundle has no captures (camera/captures.jsonl is missing or empty): no lens images, "
                         "no depth maps";
    add_flag("no_captures");
    return;
  }
  mapping::LensPoses poses = mapping::lens_poses(stamps_, poses_in_imu_frame(), captures_, camera_);
  report_.image_poses = poses.poses.size();
  report_.captures_skipped = poses.skipped;
  if (!poses.skipped.empty()) add_flag("captures_without_pose");
  io::write_file_durably(out("image_poses.json"), mapping::image_poses_document(poses).dump(2) + "\n");
  report_.outputs.push_back("image_poses.json");
  lens_poses_ = std::move(poses.poses);
  lens_images_.resize(lens_poses_.size());
  for (std::size_t i = 0; i < lens_poses_.size(); ++i) {
    if (lens_poses_[i].file.empty()) continue;
    try {
      lens_images_[i].size = io::read_jpeg_size(options_.bundle + "/" + lens_poses_[i].file);
    } catch (const io::IoError& e) {
      lens_images_[i].why_not = e.what();
    }
  }
}

// The lens poses and the map as a COLMAP text model (colmap/): one OPENCV_FISHEYE camera per lens
// (the rig's Kannala-Brandt intrinsics are OpenCV's fisheye model), each lens image named
// <capture id>/lens<k>.jpg as under the bundle's camera/ folder, world-to-camera poses.
void MappingRun::write_colmap_model(const std::vector<Eigen::Vector3f>& points) {
  std::vector<io::ColmapCamera> cameras;
  for (std::size_t k = 0; k < camera_.lenses.size(); ++k) {
    const config::LensConfig& l = camera_.lenses[k];
    // The camera at the size its images have (a still smaller than the sensor, the simulator's
    // --image-scale): the first readable image of the lens says; none: the rig's size.
    int width = l.width, height = l.height;
    KannalaBrandt i = l.intrinsics;
    for (std::size_t j = 0; j < lens_poses_.size(); ++j) {
      const std::optional<io::JpegSize>& size = lens_images_[j].size;
      if (lens_poses_[j].lens != static_cast<int>(k) || !size) continue;
      if (const auto scaled = mapping::lens_at_size(l, size->width, size->height)) {
        width = size->width;
        height = size->height;
        i = *scaled;
      }
      break;
    }
    cameras.push_back({static_cast<std::uint32_t>(k + 1), "OPENCV_FISHEYE", width, height,
                       {i.fx, i.fy, i.cx, i.cy, i.k1, i.k2, i.k3, i.k4}});
  }
  std::vector<io::ColmapImage> images;
  for (const mapping::LensPose& p : lens_poses_) {
    images.push_back({static_cast<std::uint32_t>(images.size() + 1), p.T_map_cam.inverse(),
                      static_cast<std::uint32_t>(p.lens + 1),
                      std::to_string(p.capture_id) + "/lens" + std::to_string(p.lens) + ".jpg"});
  }
  io::write_colmap_text(out("colmap"), cameras, images, points);
}

// mesh.ply: the map's points and normals through Poisson, trimmed (core/mesh). A map Poisson cannot
// mesh (too few points) is flagged, and the rest of the AR Map is still written.
void MappingRun::mesh_stage(const io::PointCloud& cloud) {
  clock_.start("mesh");
  if (!options_.mesh) return;
  mesh::PoissonParams params = options_.poisson;
  params.threads = static_cast<int>(workers_);
  mesh::PoissonReport r;
  try {
    mesh_ = mesh::poisson_mesh(cloud.points, cloud.normals, params, &r);
  } catch (const mesh::MeshError& e) {
    report_.mesh_why = e.what();
    add_flag("no_mesh");
    return;
  }
  report_.mesh = r;
  report_.mesh_vertices = mesh_.vertices.size();
  report_.mesh_triangles = mesh_.triangles.size();
  mesh::write_mesh_ply(out("mesh.ply"), mesh_);
  report_.outputs.emplace_back("mesh.ply");
}

// depth/<capture id>/lens<k>.png for every lens image with a pose, at the image's own size, and the
// image itself under images/ (the AR Map is one folder a person can carry away).
void MappingRun::depth_stage() {
  clock_.start("depth_maps");
  if (lens_poses_.empty()) return;
  struct Job {
    const mapping::LensPose* pose;
    std::size_t index;  // in lens_poses_ and ar_images_
    KannalaBrandt lens;
    int width, height;
    std::string name;  // <capture id>/lens<k>
  };
  std::vector<Job> jobs;
  for (const mapping::LensPose& p : lens_poses_) ar_images_.push_back({&p, "", ""});
  bool unusable = false;  // an image the capture lists that gave no depth map (missing, corrupt, a crop)
  for (std::size_t i = 0; i < lens_poses_.size(); ++i) {
    const mapping::LensPose& p = lens_poses_[i];
    const std::string name = std::to_string(p.capture_id) + "/lens" + std::to_string(p.lens);
    if (p.file.empty()) {
      report_.depth_skipped.push_back(name + ": the capture lists no image for this lens");
      continue;
    }
    ++report_.lens_images;
    const std::optional<io::JpegSize>& size = lens_images_[i].size;
    if (!size) {
      report_.depth_skipped.push_back(name + ": " + p.file + " is missing or not a readable JPEG (" +
                                      lens_images_[i].why_not + ")");
      unusable = true;
      continue;
    }
    const config::LensConfig& rig_lens = camera_.lenses[static_cast<std::size_t>(p.lens)];
    const auto lens = mapping::lens_at_size(rig_lens, size->width, size->height);
    if (!lens) {
      report_.depth_skipped.push_back(name + ": the image is " + std::to_string(size->width) + " x " +
                                      std::to_string(size->height) + ", not the rig's " + std::to_string(rig_lens.width) +
                                      " x " + std::to_string(rig_lens.height) + " scaled");
      unusable = true;
      continue;
    }
    std::filesystem::create_directories(out("images/" + std::to_string(p.capture_id)));
    std::filesystem::copy_file(options_.bundle + "/" + p.file, out("images/" + name + ".jpg"),
                               std::filesystem::copy_options::overwrite_existing);
    ar_images_[i].image = "images/" + name + ".jpg";
    jobs.push_back({&p, i, *lens, size->width, size->height, name});
  }
  if (unusable) add_flag("lens_images_without_depth");
  if (report_.lens_images == 0) {
    report_.images_why = "none of the " + std::to_string(captures_.size()) +
                         " captures lists a lens image (their status: no_images, lens_failed or timeout): no depth maps";
  }
  if (report_.lens_images > 0) report_.outputs.emplace_back("images/");
  if (mesh_.triangles.empty() || jobs.empty()) return;
  const mesh::MeshRayCaster caster(mesh_);
  for (const Job& j : jobs) {
    std::filesystem::create_directories(out("depth/" + std::to_string(j.pose->capture_id)));
    std::filesystem::create_directories(out("depth_preview/" + std::to_string(j.pose->capture_id)));
  }
  // Each lens's rays once for all its captures (the unprojection is most of a map's time), then one
  // lens image a core: the caster and the rays are read-only once built.
  std::vector<std::size_t> rays_of(jobs.size());
  std::vector<std::size_t> first_job;  // the job whose lens and size each ray table is for
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    std::size_t k = 0;
    while (k < first_job.size() && !(jobs[first_job[k]].pose->lens == jobs[i].pose->lens &&
                                     jobs[first_job[k]].width == jobs[i].width && jobs[first_job[k]].height == jobs[i].height)) {
      ++k;
    }
    if (k == first_job.size()) first_job.push_back(i);
    rays_of[i] = k;
  }
  std::vector<std::optional<mesh::LensRays>> rays(first_job.size());
  parallel_for(first_job.size(), workers_, [&](std::size_t k, unsigned) {
    const Job& j = jobs[first_job[k]];
    rays[k].emplace(FisheyeModel(j.lens), j.width, j.height);
  });
  parallel_for(jobs.size(), workers_, [&](std::size_t i, unsigned) {
    const Job& j = jobs[i];
    const mesh::DepthImage d = mesh::render_depth(caster, *rays[rays_of[i]], j.pose->T_map_cam);
    io::write_png_gray16(out("depth/" + j.name + ".png"), d.width, d.height, d.mm, 1);
    const render::Image preview = mapping::depth_preview(d.mm, d.width, d.height, std::max(1, d.width / 480));
    io::write_png(out("depth_preview/" + j.name + ".png"), preview.width(), preview.height(), preview.pixels());
  });
  report_.depth_maps = jobs.size();
  for (const Job& j : jobs) ar_images_[j.index].depth = "depth/" + j.name + ".png";
  report_.outputs.emplace_back("depth/");
  report_.outputs.emplace_back("depth_preview/");
}

// rig.yaml (the rig the run read) and armap.json, the AR Map's index of every file written.
void MappingRun::write_ar_map_index() {
  io::write_file_durably(out("rig.yaml"), rig_yaml_);
  report_.outputs.emplace_back("rig.yaml");
  report_.outputs.emplace_back("armap.json");
  report_.outputs.emplace_back("report.html");
  static const std::map<std::string, std::string> kWhat = {
      {"map.ply", "the point-cloud map: float x y z, nx ny nz, uint32 observations"},
      {"map.pcd", "the same map, PCD binary_compressed"},
      {"mesh.ply", "the map's surface, Poisson, trimmed where the walk saw nothing"},
      {"trajectory.tum", "every sweep's pose T_map_base, TUM format (TST seconds)"},
      {"image_poses.json", "every capture's lens poses at its shutter"},
      {"images/", "the lens images, <capture id>/lens<k>.jpg"},
      {"depth/", "each lens image's depth map, <capture id>/lens<k>.png, 16-bit mm ray range"},
      {"colmap/", "COLMAP text model: cameras.txt (OPENCV_FISHEYE), images.txt, points3D.txt"},
      {"loops.json", "every loop candidate with its signals and verdict"},
      {"mounts.yaml", "both lidars' mounts in the IMU's frame with their uncertainty"},
      {"mount_rig_fragment.yaml", "the corrected lidar mounts, to paste into the rig file"},
      {"topview.png", "the map from above with the walk and the accepted loops"},
      {"summary.json", "the run: stages, figures, flags"},
      {"rig.yaml", "the rig file the run used (before the mount corrections)"},
      {"depth_preview/", "pictures of the depth maps for report.html (8-bit colour)"},
      {"report.html", "the page to open first: top view, run, captures with their depth maps, every file"},
      {"armap.json", "this index"}};
  mapping::ArMapIndex index;
  index.version = tools::version_line("armap-map");
  index.bundle = options_.bundle;
  index.rig = "rig.yaml";
  for (const std::string& name : report_.outputs) {
    const auto it = kWhat.find(name);
    index.files.push_back({name, it == kWhat.end() ? "" : it->second});
  }
  index.images = ar_images_;
  const nlohmann::json document = mapping::ar_map_document(index);
  io::write_file_durably(out("armap.json"), document.dump(2) + "\n");
  // The page without an evaluation (armap-eval rewrites it with one); the summary as it stands.
  mapping::ReportPage page;
  page.title = "AR Map of " + std::filesystem::path(options_.bundle).filename().string();
  page.ar_map = document;
  MappingReport so_far = report_;
  so_far.stages = clock_.stages();
  page.summary = summary_json(so_far, /*complete=*/true);
  io::write_file_durably(out("report.html"), mapping::report_html(page));
}

stable_map::RangeRunner MappingRun::on_every_core() const {
  return [workers = workers_](std::size_t n, const std::function<void(std::size_t, std::size_t)>& f) {
    constexpr std::size_t kChunk = 1 << 16;
    parallel_for((n + kChunk - 1) / kChunk, workers,
                 [&](std::size_t c, unsigned) { f(c * kChunk, std::min(n, (c + 1) * kChunk)); });
  };
}

void MappingRun::map_stage() {
  clock_.start("map");
  if (report_.mount) lidar_in_base_[kTiltedLidar] = report_.mount->T_base_lidar.translation();
  const mapping::RayOrigins rays(stamps_, final_poses_, lidar_in_base_);
  // One fusion per core, each owning alternate x slabs of the map and fed every sweep
  // (stable_map::FusionParams::partitions): the merged map is the one-thread map voxel for voxel.
  const unsigned parts = std::max(1u, workers_);
  std::vector<stable_map::MapFusion> fusions;
  for (unsigned k = 0; k < parts; ++k) {
    stable_map::FusionParams params = options_.fusion;
    params.partitions = parts;
    params.partition = k;
    fusions.emplace_back(params);
  }
  io::ScanSpoolReader spool(out(kSpoolFile));
  // Sweeps go to the fusions a batch at a time: a sweep's points fall mostly in the slab the
  // operator stands in, so one sweep at a time would leave the other partitions waiting. A batch
  // is read from the spool in order, moved into the map frame on every core (each sweep its own
  // slot), then fused on every core.
  constexpr std::size_t kBatch = 32;
  std::vector<Scan> scans(kBatch);
  std::vector<std::uint64_t> indices(kBatch);
  std::vector<std::vector<Eigen::Vector3f>> points(kBatch), origins(kBatch);
  std::size_t batched = 0;
  std::uint64_t fused = 0;
  const auto fuse_batch = [&] {
    parallel_for(batched, parts, [&](std::size_t b, unsigned) {
      // The optimisation's mount: the tilted lidar's points move by its base-frame correction.
      if (report_.mount) move_lidar_points(scans[b], kTiltedLidar, report_.mount->correction);
      rays.to_map(static_cast<std::size_t>(indices[b]), scans[b], points[b], origins[b]);
    });
    parallel_for(fusions.size(), parts, [&](std::size_t k, unsigned) {
      for (std::size_t b = 0; b < batched; ++b) fusions[k].add_scan(points[b], origins[b]);
    });
    fused += batched;
    batched = 0;
    progress_.update(kOdometryShare + kLoopShare + kOptimiseShare + kMapShare * static_cast<double>(fused) / static_cast<double>(std::max<std::size_t>(report_.sweeps, 1)),
                     "map", static_cast<double>(fused), "sweeps");
  };
  while (spool.next(indices[batched], scans[batched])) {
    if (++batched == kBatch) fuse_batch();
  }
  if (batched > 0) fuse_batch();
  report_.spool_damage = spool.damage();
  if (!report_.spool_damage.empty() || fused != report_.sweeps) {
    throw std::runtime_error(out(kSpoolFile) + ": " + std::to_string(fused) + " of " + std::to_string(report_.sweeps) +
                             " sweeps read back" + (report_.spool_damage.empty() ? "" : ": " + report_.spool_damage));
  }
  const auto support_start = std::chrono::steady_clock::now();
  std::vector<std::vector<stable_map::MapPoint>> outputs(fusions.size());
  parallel_for(fusions.size(), parts, [&](std::size_t k, unsigned) { outputs[k] = fusions[k].output(); });
  // Every partition is fed every point and casts every ray: any one of them counts them all.
  report_.fused_points = fusions.front().stats().points_in;
  report_.rays_cast = fusions.front().stats().rays_cast;
  const std::vector<Eigen::Vector3f> walk(fusions.front().walk().begin(), fusions.front().walk().end());
  fusions.clear();  // the voxels are in the outputs now: their memory goes before the merge needs its own
  // The surface support's verdicts are independent within a pass: chunks of the map on every core.
  map_ = stable_map::merge_partitions(outputs, options_.fusion, walk, on_every_core(), &report_.support);
  report_.support_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - support_start).count();
  report_.map_points_by_support = static_cast<std::size_t>(
      std::count_if(map_.begin(), map_.end(), [](const stable_map::MapPoint& p) { return p.low_count; }));
}

void MappingRun::write_outputs() {
  clock_.start("outputs");
  const std::vector<Pose3d> poses = poses_in_imu_frame();
  std::vector<Eigen::Vector3d> path;
  path.reserve(poses.size());
  for (const Pose3d& T : poses) path.push_back(T.translation());
  mapping::MapCloudStats cloud_stats;
  const io::PointCloud cloud = mapping::map_cloud(map_, options_.normals, &cloud_stats, on_every_core());
  report_.map_points = cloud_stats.points;
  report_.map_points_without_normal = cloud_stats.without_normal;
  std::vector<io::TumPose> trajectory;
  trajectory.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) trajectory.push_back({tst_to_seconds(stamps_[i]), poses[i]});
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> loop_segments;
  for (const loop::LoopResult& r : loops_) {
    if (!r.accepted()) continue;
    loop_segments.emplace_back(T_map_submap_[r.candidate.older].translation(), T_map_submap_[r.candidate.newer].translation());
  }
  // The files are independent: the PCD's compression, the PLY, the picture and the COLMAP model on
  // every core.
  parallel_for(4, workers_, [&](std::size_t k, unsigned) {
    if (k == 3) {
      if (!lens_poses_.empty()) write_colmap_model(cloud.points);
    } else if (k == 0) {
      io::write_pcd(out("map.pcd"), cloud, io::PcdFormat::kBinaryCompressed);
    } else if (k == 1) {
      io::write_ply(out("map.ply"), cloud);
      io::write_tum(out("trajectory.tum"), trajectory);
    } else {
      const render::Image picture = mapping::top_view_picture(cloud.points, path, loop_segments);
      io::write_png(out("topview.png"), picture.width(), picture.height(), picture.pixels());
    }
  });
  if (!lens_poses_.empty()) report_.outputs.emplace_back("colmap/");
  for (const char* name : {"map.ply", "map.pcd", "trajectory.tum", "topview.png", "summary.json"}) {
    report_.outputs.emplace_back(name);
  }
  mesh_stage(cloud);
  depth_stage();
  write_ar_map_index();
  progress_.update(1.0, "outputs", 1, "files");
  clock_.stop();
  report_.stages = clock_.stages();
  report_.peak_rss_mb = StageClock::peak_rss_mb();
  write_summary_json(out("summary.json"), report_, /*complete=*/true);
}

}  // namespace armap::tools
