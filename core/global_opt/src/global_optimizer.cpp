// optimise(): the pose graph, then rounds of point-to-plane association and solve, with the mount
// as one more parameter block when asked. Ceres stays inside this file and residuals.hpp.
#include "armap/global_opt/global_optimizer.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include <ceres/ceres.h>

#include <Eigen/Cholesky>

#include "armap/gicp/kd_tree.hpp"
#include "armap/global_opt/plane_fit.hpp"
#include "residuals.hpp"

namespace armap::global_opt {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("global_opt: " + what);
}

// sqrt(information) as the upper Cholesky factor U (information = U^T U), so |U e|^2 = e^T I e.
Matrix6d sqrt_information(const Matrix6d& info, const std::string& edge) {
  require(info.allFinite(), edge + ": information is not finite");
  require((info - info.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * std::max(1.0, info.cwiseAbs().maxCoeff()),
          edge + ": information is not symmetric");
  const Eigen::LLT<Matrix6d> llt(info);
  require(llt.info() == Eigen::Success, edge + ": information is not positive definite");
  return llt.matrixU();
}

void validate(std::span<const submap::Submap> submaps, std::span<const OdometryEdge> odometry,
              std::span<const LoopEdge> loops, const GlobalOptParams& p) {
  require(!submaps.empty(), "no submaps");
  for (std::size_t i = 0; i < submaps.size(); ++i) {
    require(submaps[i].index == i, "submap at position " + std::to_string(i) + " has index " +
                                       std::to_string(submaps[i].index));
    require(pose_finite(submaps[i].T_map_submap), "submap " + std::to_string(i) + " has a non-finite pose");
    require(submaps[i].point_scan.size() == submaps[i].points.size(),
            "submap " + std::to_string(i) + ": point_scan and points differ in size");
  }
  const auto edge_ok = [&](std::size_t a, std::size_t b, const Pose3d& T, const std::string& name) {
    require(a < submaps.size() && b < submaps.size(),
            name + " joins submap " + std::to_string(a) + " and " + std::to_string(b) + " of " +
                std::to_string(submaps.size()));
    require(a != b, name + " joins submap " + std::to_string(a) + " to itself");
    require(pose_finite(T), name + " has a non-finite pose");
  };
  for (const OdometryEdge& e : odometry) edge_ok(e.from, e.to, e.T_from_to, "odometry edge");
  for (const LoopEdge& e : loops) edge_ok(e.older, e.newer, e.T_older_newer, "loop edge");
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  require(positive(p.pose_weight) && positive(p.loop_robust_scale), "pose_weight and loop_robust_scale must be > 0");
  require(p.outer_iterations >= 1 && p.max_solver_iterations >= 1, "outer_iterations and max_solver_iterations must be >= 1");
  const PlaneTermParams& q = p.planes;
  require(q.neighbours >= 3 && q.neighbours <= gicp::KdTree::kMaxK, "planes.neighbours must be in [3, 64]");
  require(positive(q.max_plane_offset_m) && positive(q.max_neighbour_distance_m) && positive(q.max_point_distance_m) &&
              positive(q.sigma_m) &&
              positive(q.robust_scale_m),
          "planes: distances, sigma_m and robust_scale_m must be > 0");
  require(q.max_points_per_pair > 0 && q.max_points_per_submap > 0, "planes: point limits must be > 0");
  if (p.estimate_mount) {
    require(p.point_to_plane, "estimate_mount needs point_to_plane");
    require(pose_finite(p.mount.T_base_lidar), "mount.T_base_lidar is not finite");
    require(p.mount.lidar_id != p.mount.reference_lidar_id, "mount.lidar_id equals reference_lidar_id");
  }
}

// One submap pose as Ceres parameter blocks.
struct PoseBlock {
  std::array<double, 4> q;  // x y z w
  std::array<double, 3> t;
  explicit PoseBlock(const Pose3d& T) {
    const Eigen::Quaterniond& r = T.rotation();
    q = {r.x(), r.y(), r.z(), r.w()};
    t = {T.translation().x(), T.translation().y(), T.translation().z()};
  }
  Pose3d pose() const { return {Eigen::Quaterniond(q[3], q[0], q[1], q[2]), Eigen::Vector3d(t[0], t[1], t[2])}; }
};

// T_submap_scan at a fractional position in the submap's sweeps.
Pose3d scan_pose_at(const submap::Submap& s, float position) {
  const std::size_t n = s.T_submap_scan.size();
  if (n == 0) return {};
  const double pos = std::clamp(static_cast<double>(position), 0.0, static_cast<double>(n - 1));
  const auto i0 = static_cast<std::size_t>(std::floor(pos));
  if (i0 + 1 >= n) return s.T_submap_scan[n - 1];
  return interpolate(s.T_submap_scan[i0], s.T_submap_scan[i0 + 1], pos - static_cast<double>(i0));
}

struct Range {
  std::size_t begin = 0, end = 0;
  std::size_t size() const { return end - begin; }
};

Range lidar_range(const submap::Submap& s, std::uint8_t id) {
  for (const auto& r : s.lidars) {
    if (r.lidar_id == id) return {r.begin, r.end};
  }
  return {};
}

// What association needs of one submap: its target tree (all points, or the reference lidar's when
// the mount is estimated), its source points and, for the estimated lidar's points, the viewpoint V
// and the point in that lidar's frame.
struct SubmapTerms {
  Range target;
  gicp::KdTree tree;
  Range tilted;  // the estimated lidar's points (empty unless estimate_mount)
  std::vector<Pose3d> V;          // per tilted point: T_submap_lidar of its sweep
  std::vector<Eigen::Vector3d> q;  // per tilted point: in that lidar's frame
};

class Optimiser {
 public:
  Optimiser(std::span<const submap::Submap> submaps, std::span<const OdometryEdge> odometry,
            std::span<const LoopEdge> loops, const GlobalOptParams& p)
      : submaps_(submaps), odometry_(odometry), loops_(loops), p_(p),
        plane_loss_(p.planes.robust_scale_m / p.planes.sigma_m), loop_loss_(p.loop_robust_scale),
        loop_scaled_(&loop_loss_, p.pose_weight, ceres::DO_NOT_TAKE_OWNERSHIP),
        odometry_scaled_(nullptr, p.pose_weight, ceres::DO_NOT_TAKE_OWNERSHIP) {
    for (const submap::Submap& s : submaps) poses_.emplace_back(s.T_map_submap);
    for (const OdometryEdge& e : odometry) {
      odometry_sqrt_.push_back(sqrt_information(e.information, "odometry edge " + std::to_string(e.from) + "-" +
                                                                   std::to_string(e.to)));
    }
    for (const LoopEdge& e : loops) {
      loop_sqrt_.push_back(sqrt_information(e.information, "loop edge " + std::to_string(e.older) + "-" +
                                                               std::to_string(e.newer)));
    }
    std::set<std::pair<std::size_t, std::size_t>> seen;
    for (std::size_t i = 1; p.planes.consecutive_pairs && i < submaps.size(); ++i) {
      if (seen.insert({i - 1, i}).second) pairs_.push_back({i - 1, i});
    }
    for (const LoopEdge& e : loops) {
      if (seen.insert({e.older, e.newer}).second) pairs_.push_back({e.older, e.newer});
    }
  }

  GlobalOptResult run() {
    GlobalOptResult out;
    {
      ceres::Problem problem(problem_options());
      add_pose_terms(problem);
      out.pose_graph = solve(problem, 50);
    }
    if (p_.point_to_plane) {
      prepare_terms();
      for (int k = 0; k < p_.outer_iterations; ++k) {
        ceres::Problem problem(problem_options());
        add_pose_terms(problem);
        const auto t0 = Clock::now();
        SolveStats stats = add_plane_terms(problem);
        stats.associate_s = seconds_since(t0);
        const SolveStats solved = solve(problem, p_.max_solver_iterations);
        stats.initial_cost = solved.initial_cost;
        stats.final_cost = solved.final_cost;
        stats.solver_iterations = solved.solver_iterations;
        stats.solve_s = solved.solve_s;
        out.outer.push_back(stats);
        if (p_.estimate_mount && k + 1 == p_.outer_iterations) {
          const auto tc = Clock::now();
          out.mount = mount_estimate(problem);
          out.covariance_s = seconds_since(tc);
        }
      }
    }
    for (const PoseBlock& b : poses_) out.T_map_submap.push_back(b.pose());
    return out;
  }

 private:
  static ceres::Problem::Options problem_options() {
    ceres::Problem::Options o;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }

  void add_pose_block(ceres::Problem& problem, std::size_t i) {
    PoseBlock& b = poses_[i];
    if (problem.HasParameterBlock(b.q.data())) return;
    problem.AddParameterBlock(b.q.data(), 4, &quaternion_);
    problem.AddParameterBlock(b.t.data(), 3);
    if (i == 0) {  // the gauge: the first submap stays where the odometry put it
      problem.SetParameterBlockConstant(b.q.data());
      problem.SetParameterBlockConstant(b.t.data());
    }
  }

  void add_pose_terms(ceres::Problem& problem) {
    for (std::size_t i = 0; i < poses_.size(); ++i) add_pose_block(problem, i);
    const auto add = [&](std::size_t a, std::size_t b, const Pose3d& M, const Matrix6d& L, ceres::LossFunction* loss) {
      auto* cost = new ceres::AutoDiffCostFunction<detail::PoseEdgeResidual, 6, 4, 3, 4, 3>(
          new detail::PoseEdgeResidual(M, L));
      problem.AddResidualBlock(cost, loss, poses_[a].q.data(), poses_[a].t.data(), poses_[b].q.data(),
                               poses_[b].t.data());
    };
    for (std::size_t k = 0; k < odometry_.size(); ++k) {
      add(odometry_[k].from, odometry_[k].to, odometry_[k].T_from_to, odometry_sqrt_[k], &odometry_scaled_);
    }
    for (std::size_t k = 0; k < loops_.size(); ++k) {
      add(loops_[k].older, loops_[k].newer, loops_[k].T_older_newer, loop_sqrt_[k], &loop_scaled_);
    }
  }

  void prepare_terms() {
    terms_.resize(submaps_.size());
    for (std::size_t i = 0; i < submaps_.size(); ++i) {
      const submap::Submap& s = submaps_[i];
      SubmapTerms& t = terms_[i];
      t.target = p_.estimate_mount ? lidar_range(s, p_.mount.reference_lidar_id) : Range{0, s.points.size()};
      t.tree = gicp::KdTree(std::span(s.points).subspan(t.target.begin, t.target.size()));
      if (!p_.estimate_mount) continue;
      t.tilted = lidar_range(s, p_.mount.lidar_id);
      for (std::size_t j = t.tilted.begin; j < t.tilted.end; ++j) {
        const Pose3d V = scan_pose_at(s, s.point_scan[j]) * p_.mount.T_base_lidar;
        t.V.push_back(V);
        t.q.push_back(V.inverse() * s.points[j].cast<double>());
      }
    }
  }

  Pose3d delta() const {
    return {Eigen::Quaterniond(mount_q_[3], mount_q_[0], mount_q_[1], mount_q_[2]),
            Eigen::Vector3d(mount_t_[0], mount_t_[1], mount_t_[2])};
  }

  // The plane of `target` nearest to p (in target's frame), if the paper's test accepts it.
  std::optional<Plane> plane_at(const submap::Submap& target_submap, const SubmapTerms& target,
                                const Eigen::Vector3d& p) const {
    const PlaneTermParams& q = p_.planes;
    std::array<gicp::Neighbour, gicp::KdTree::kMaxK> nn;
    const float r2 = static_cast<float>(q.max_neighbour_distance_m * q.max_neighbour_distance_m);
    const int found = target.tree.knn(p.cast<float>(), q.neighbours, r2, nn.data());
    if (found < q.neighbours) return std::nullopt;
    std::array<Eigen::Vector3f, gicp::KdTree::kMaxK> pts;
    for (int k = 0; k < found; ++k) {
      pts[static_cast<std::size_t>(k)] =
          target_submap.points[target.target.begin + static_cast<std::size_t>(nn[static_cast<std::size_t>(k)].index)];
    }
    auto plane = fit_plane(std::span(pts.data(), static_cast<std::size_t>(found)), q.max_plane_offset_m);
    if (!plane || std::abs(plane->distance(p)) > q.max_point_distance_m) return std::nullopt;
    return plane;
  }

  SolveStats add_plane_terms(ceres::Problem& problem) {
    SolveStats stats;
    const PlaneTermParams& q = p_.planes;
    const Pose3d D = delta();
    bool mount_added = false;
    const auto add_mount_block = [&] {
      if (mount_added) return;
      problem.AddParameterBlock(mount_q_.data(), 4, &quaternion_);
      problem.AddParameterBlock(mount_t_.data(), 3);
      mount_added = true;
    };
    mount_terms_ = 0;
    for (const auto& [a, b] : pairs_) {
      const submap::Submap& sa = submaps_[a];
      const submap::Submap& sb = submaps_[b];
      const Pose3d T_a_b = poses_[a].pose().inverse() * poses_[b].pose();
      const std::size_t n = sb.points.size();
      const std::size_t stride = std::max<std::size_t>(1, (n + q.max_points_per_pair - 1) / q.max_points_per_pair);
      std::size_t added = 0;
      for (std::size_t j = 0; j < n; j += stride) {
        const SubmapTerms& tb = terms_[b];
        const bool tilted = p_.estimate_mount && j >= tb.tilted.begin && j < tb.tilted.end;
        const bool reference = !p_.estimate_mount || (j >= tb.target.begin && j < tb.target.end);
        if (!tilted && !reference) continue;  // a third lidar's points: neither reference nor estimated
        const std::size_t m = j - tb.tilted.begin;
        const Eigen::Vector3d p_b = tilted ? tb.V[m] * (D * tb.q[m]) : sb.points[j].cast<double>();
        const auto plane = plane_at(sa, terms_[a], T_a_b * p_b);
        if (!plane) continue;
        if (tilted) {
          add_mount_block();
          auto* cost = new ceres::AutoDiffCostFunction<detail::MountPlaneResidual, 1, 4, 3, 4, 3, 4, 3>(
              new detail::MountPlaneResidual(tb.V[m], tb.q[m], plane->normal, plane->centroid, q.sigma_m));
          problem.AddResidualBlock(cost, &plane_loss_, poses_[a].q.data(), poses_[a].t.data(), poses_[b].q.data(),
                                   poses_[b].t.data(), mount_q_.data(), mount_t_.data());
          ++mount_terms_;
        } else {
          auto* cost = new ceres::AutoDiffCostFunction<detail::PlaneResidual, 1, 4, 3, 4, 3>(
              new detail::PlaneResidual(sb.points[j].cast<double>(), plane->normal, plane->centroid, q.sigma_m));
          problem.AddResidualBlock(cost, &plane_loss_, poses_[a].q.data(), poses_[a].t.data(), poses_[b].q.data(),
                                   poses_[b].t.data());
        }
        ++added;
      }
      stats.plane_terms += added;
      stats.pairs += added > 0 ? 1 : 0;
    }
    if (p_.estimate_mount) {
      // Inside each submap: the estimated lidar's points against the reference lidar's planes.
      for (std::size_t i = 0; i < submaps_.size(); ++i) {
        const SubmapTerms& t = terms_[i];
        const std::size_t n = t.tilted.size();
        const std::size_t stride =
            std::max<std::size_t>(1, (n + q.max_points_per_submap - 1) / q.max_points_per_submap);
        for (std::size_t m = 0; m < n; m += stride) {
          const auto plane = plane_at(submaps_[i], t, t.V[m] * (D * t.q[m]));
          if (!plane) continue;
          add_mount_block();
          auto* cost = new ceres::AutoDiffCostFunction<detail::MountOnlyPlaneResidual, 1, 4, 3>(
              new detail::MountOnlyPlaneResidual(t.V[m], t.q[m], plane->normal, plane->centroid, q.sigma_m));
          problem.AddResidualBlock(cost, &plane_loss_, mount_q_.data(), mount_t_.data());
          ++mount_terms_;
          ++stats.plane_terms;
        }
      }
    }
    return stats;
  }

  SolveStats solve(ceres::Problem& problem, int max_iterations) {
    ceres::Solver::Options o;
    o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    o.max_num_iterations = max_iterations;
    o.num_threads = 1;
    o.logging_type = ceres::SILENT;
    o.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    SolveStats s;
    if (problem.NumResiduals() == 0) return s;  // one submap and nothing else: nothing to move
    const auto t0 = Clock::now();
    ceres::Solve(o, &problem, &summary);
    s.solve_s = seconds_since(t0);
    s.initial_cost = summary.initial_cost;
    s.final_cost = summary.final_cost;
    s.solver_iterations = static_cast<int>(summary.iterations.size()) - 1;
    residuals_ = summary.num_residuals_reduced;
    parameters_ = summary.num_effective_parameters_reduced;
    last_cost_ = summary.final_cost;
    return s;
  }

  MountEstimate mount_estimate(ceres::Problem& problem) {
    MountEstimate m;
    m.delta = delta();
    m.T_base_lidar = p_.mount.T_base_lidar * m.delta;
    m.correction = m.T_base_lidar * p_.mount.T_base_lidar.inverse();
    m.terms = mount_terms_;
    if (mount_terms_ == 0 || !problem.HasParameterBlock(mount_q_.data())) return m;
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::SPARSE_QR;
    co.num_threads = 1;
    ceres::Covariance covariance(co);
    const std::vector<std::pair<const double*, const double*>> blocks = {
        {mount_q_.data(), mount_q_.data()}, {mount_t_.data(), mount_t_.data()}, {mount_q_.data(), mount_t_.data()}};
    if (!covariance.Compute(blocks, &problem)) return m;
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> c;
    if (!covariance.GetCovarianceMatrixInTangentSpace({mount_q_.data(), mount_t_.data()}, c.data())) return m;
    // EigenQuaternionManifold's tangent is half the rotation vector (Plus(q, d) = [cos|d|, sin|d| d/|d|] q),
    // applied on the left; delta is near the identity, so left and right agree to first order.
    Vector6d s;
    s << 2, 2, 2, 1, 1, 1;
    const double variance_factor =
        residuals_ > parameters_ ? 2.0 * last_cost_ / static_cast<double>(residuals_ - parameters_) : 1.0;
    m.covariance = s.asDiagonal() * Matrix6d(c) * s.asDiagonal() * variance_factor;
    m.sigma = m.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
    m.covariance_ok = m.covariance.allFinite();
    return m;
  }

  std::span<const submap::Submap> submaps_;
  std::span<const OdometryEdge> odometry_;
  std::span<const LoopEdge> loops_;
  GlobalOptParams p_;
  ceres::EigenQuaternionManifold quaternion_;
  ceres::CauchyLoss plane_loss_;
  ceres::HuberLoss loop_loss_;  // convex: a drift many loop sigmas long still pulls the whole way (a Cauchy gave up on it)
  ceres::ScaledLoss loop_scaled_, odometry_scaled_;
  std::vector<PoseBlock> poses_;
  std::vector<Matrix6d> odometry_sqrt_, loop_sqrt_;
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;  // (target, source): consecutive, then loops
  std::vector<SubmapTerms> terms_;
  std::array<double, 4> mount_q_{0, 0, 0, 1};
  std::array<double, 3> mount_t_{0, 0, 0};
  std::size_t mount_terms_ = 0;
  int residuals_ = 0, parameters_ = 0;
  double last_cost_ = 0;
};

}  // namespace

GlobalOptResult optimise(std::span<const submap::Submap> submaps, std::span<const OdometryEdge> odometry,
                         std::span<const LoopEdge> loops, const GlobalOptParams& params) {
  validate(submaps, odometry, loops, params);
  Optimiser o(submaps, odometry, loops, params);
  return o.run();
}

std::vector<ScanPose> scan_poses(std::span<const submap::Submap> submaps, std::span<const Pose3d> T_map_submap) {
  require(submaps.size() == T_map_submap.size(), "scan_poses: " + std::to_string(submaps.size()) + " submaps but " +
                                                     std::to_string(T_map_submap.size()) + " poses");
  std::vector<ScanPose> out;
  for (std::size_t i = 0; i < submaps.size(); ++i) {
    const submap::Submap& s = submaps[i];
    require(s.scans.size() == s.T_submap_scan.size() && s.scans.size() == s.scan_stamps_tst_us.size(),
            "scan_poses: submap " + std::to_string(i) + " has inconsistent sweep lists");
    for (std::size_t k = 0; k < s.scans.size(); ++k) {
      out.push_back({s.scans[k], s.scan_stamps_tst_us[k], T_map_submap[i] * s.T_submap_scan[k]});
    }
  }
  return out;
}

}  // namespace armap::global_opt

namespace armap::global_opt {

std::vector<ScanPose> scan_poses_blended(std::span<const submap::Submap> submaps, std::span<const Pose3d> T_map_submap) {
  std::vector<ScanPose> out = scan_poses(submaps, T_map_submap);  // validates; T_map_base replaced below
  std::vector<Pose3d> C;
  for (std::size_t i = 0; i < submaps.size(); ++i) C.push_back(T_map_submap[i] * submaps[i].T_map_submap.inverse());
  std::size_t k = 0;
  for (std::size_t i = 0; i < submaps.size(); ++i) {
    const submap::Submap& s = submaps[i];
    for (std::size_t j = 0; j < s.scans.size(); ++j, ++k) {
      const TstUs t = s.scan_stamps_tst_us[j];
      const Pose3d T_odom = s.T_map_submap * s.T_submap_scan[j];
      // The two submaps whose middle sweeps bracket this sweep.
      std::size_t a = i, b = i;
      if (t < s.stamp_tst_us && i > 0) a = i - 1;
      if (t > s.stamp_tst_us && i + 1 < submaps.size()) b = i + 1;
      const TstUs ta = submaps[a].stamp_tst_us, tb = submaps[b].stamp_tst_us;
      const double f = tb > ta ? static_cast<double>(t - ta) / static_cast<double>(tb - ta) : 0.0;
      out[k].T_map_base = interpolate(C[a], C[b], std::clamp(f, 0.0, 1.0)) * T_odom;
    }
  }
  return out;
}

}  // namespace armap::global_opt
