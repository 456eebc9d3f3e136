// GICP on a loop-closure pair, one core: two submaps ray cast in the simulated office (both lidars,
// 11 poses over 2 s each, 1 cm range noise, people walking), the second the walk's revisit of the
// first one's place 55 s later; initial guess the truth off by 0.3 m and 3 degrees. Beside it PCL's
// pcl::GeneralizedIterativeClosestPoint on the same voxelised clouds (when PCL was found).
//
//   taskset -c 1 build/bench/gicp/gicp_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// Counters: target / source points after voxelisation, the result's error against the truth
// (err_mm, err_deg), iterations, inlier ratio. Figures: core/gicp/README.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>

#include "armap/gicp/gicp.hpp"
#include "armap/gicp/prepared_cloud.hpp"
#include "armap/gicp/voxel_grid.hpp"
#include "armap/registration/voxel_hash.hpp"
#include "submap_pair.hpp"

#ifdef ARMAP_WITH_PCL
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#endif

namespace armap::gicp::bench {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The loop candidate's initial guess: the truth off by 0.3 m and 3 degrees on mixed axes.
Pose3d initial_guess(const Pose3d& truth, double shift_m = 0.3, double angle_deg = 3.0) {
  return truth * Pose3d(so3_exp(angle_deg * kDeg * Eigen::Vector3d(0.3, -0.5, 1.0).normalized()),
                        shift_m * Eigen::Vector3d(1.0, 1.0, -0.5).normalized());
}

double error_mm(const Pose3d& result, const Pose3d& truth) {
  return 1e3 * (result.translation() - truth.translation()).norm();
}
double error_deg(const Pose3d& result, const Pose3d& truth) {
  return rotation_angle_between(result.rotation(), truth.rotation()) / kDeg;
}
void report_error(benchmark::State& state, const Pose3d& result, const Pose3d& truth) {
  state.counters["err_mm"] = error_mm(result, truth);
  state.counters["err_deg"] = error_deg(result, truth);
}

// A counter of time per item (query, point), n items per benchmark iteration.
void time_per_item(benchmark::State& state, const char* name, std::size_t n) {
  state.counters[name] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                                         benchmark::Counter::kInvert);
}

// The defaults but for the kernel (0 none, 1 Huber, 2 Cauchy), its scale, the correspondence
// distance and the scale's annealing factor (percent).
GicpParams gicp_params(std::int64_t kernel, std::int64_t scale_mm, std::int64_t correspondence_mm = 1000,
                       std::int64_t anneal_percent = 10, std::int64_t coarse_stride = 4) {
  GicpParams gp;
  gp.coarse_stride = static_cast<int>(coarse_stride);
  gp.robust_scale_anneal = static_cast<double>(anneal_percent) * 0.01;
  gp.kernel.reset();
  if (kernel == 1) gp.kernel = registration::RobustKernel::kHuber;
  if (kernel == 2) gp.kernel = registration::RobustKernel::kCauchy;
  gp.robust_scale_m = static_cast<double>(scale_mm) * 1e-3;
  gp.max_correspondence_distance_m = static_cast<double>(correspondence_mm) * 1e-3;
  return gp;
}

struct Fixture {
  SubmapPair pair = make_submap_pair();  // t = 10 s and its revisit: 21.7k / 21.7k points at 0.1 m
  Pose3d initial = initial_guess(pair.T_target_source);
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// The accuracy sweep: a submap every 10 s over the first lap (t = 5 ... 95 s: corridors, offices,
// the meeting room), each with the walk's closest pass 30-200 s later (the second lap).
constexpr int kSweepPairs = 10;
const std::vector<SubmapPair>& sweep_pairs() {
  static const std::vector<SubmapPair> pairs = [] {
    std::vector<SubmapPair> out;
    for (int i = 0; i < kSweepPairs; ++i) {
      SubmapPairSpec spec;
      spec.target_time_s = 5.0 + 10.0 * i;
      spec.revisit_window_s = 170.0;
      out.push_back(make_submap_pair(spec));
    }
    return out;
  }();
  return pairs;
}

struct SweepErrors {
  double sum_mm = 0, max_mm = 0, sum_deg = 0, max_deg = 0;
  int pairs = 0, over_1cm = 0;
  void add(const Pose3d& result, const Pose3d& truth) {
    const double mm = error_mm(result, truth), deg = error_deg(result, truth);
    sum_mm += mm;
    sum_deg += deg;
    max_mm = std::max(max_mm, mm);
    max_deg = std::max(max_deg, deg);
    over_1cm += mm > 10.0 ? 1 : 0;
    ++pairs;
  }
  void report(benchmark::State& state) const {
    state.counters["mean_mm"] = sum_mm / pairs;
    state.counters["max_mm"] = max_mm;
    state.counters["mean_deg"] = sum_deg / pairs;
    state.counters["max_deg"] = max_deg;
    state.counters["over_1cm"] = over_1cm;
  }
};

// Voxelised clouds, cached per voxel size (mm).
const std::array<std::vector<Eigen::Vector3f>, 2>& voxelised(int voxel_mm) {
  static std::vector<std::pair<int, std::array<std::vector<Eigen::Vector3f>, 2>>> cache;
  for (const auto& [mm, clouds] : cache)
    if (mm == voxel_mm) return clouds;
  const Fixture& f = fixture();
  cache.push_back({voxel_mm, {voxel_downsample(f.pair.target, voxel_mm * 1e-3), voxel_downsample(f.pair.source, voxel_mm * 1e-3)}});
  return cache.back().second;
}

void report(benchmark::State& state, const Pose3d& result, int iterations, int target_points, int source_points) {
  report_error(state, result, fixture().pair.T_target_source);
  state.counters["iterations"] = iterations;
  state.counters["target_pts"] = target_points;
  state.counters["source_pts"] = source_points;
}

PreprocessParams preprocess_params(int voxel_mm, int k) {
  PreprocessParams p;
  p.voxel_size_m = voxel_mm * 1e-3;
  p.covariance.neighbours = k;
  return p;
}

// Raw submaps -> voxels, normals, trees (both clouds).
void BM_Preprocess(benchmark::State& state) {
  const Fixture& f = fixture();
  const PreprocessParams p = preprocess_params(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::size_t n = 0, bytes = 0;
  for (auto _ : state) {
    const PreparedCloud t = preprocess(f.pair.target, p);
    const PreparedCloud s = preprocess(f.pair.source, p);
    n = t.size() + s.size();
    bytes = t.memory_bytes() + s.memory_bytes();
    benchmark::DoNotOptimize(n);
  }
  state.counters["raw_pts"] = static_cast<double>(f.pair.target.size() + f.pair.source.size());
  state.counters["kept_pts"] = static_cast<double>(n);
  state.counters["bytes_per_pt"] = static_cast<double>(bytes) / static_cast<double>(n);
}

void BM_Voxelise(benchmark::State& state) {
  const Fixture& f = fixture();
  const double voxel = static_cast<double>(state.range(0)) * 1e-3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(voxel_downsample(f.pair.target, voxel).data());
    benchmark::DoNotOptimize(voxel_downsample(f.pair.source, voxel).data());
  }
}

// Voxelised clouds -> normals and trees, then align: what PCL's align does from the same input.
// Args: voxel mm, k, kernel (0 none, 1 Huber, 2 Cauchy), robust scale mm.
void BM_Pair(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto& clouds = voxelised(static_cast<int>(state.range(0)));
  PreprocessParams p = preprocess_params(0, static_cast<int>(state.range(1)));
  Gicp gicp(gicp_params(state.range(2), state.range(3)));
  GicpResult r;
  for (auto _ : state) {
    const PreparedCloud t = preprocess(clouds[0], p);
    const PreparedCloud s = preprocess(clouds[1], p);
    r = gicp.align(t, s, f.initial);
    benchmark::DoNotOptimize(r.T_target_source);
  }
  report(state, r.T_target_source, r.iterations, r.target_points, r.source_points);
  state.counters["inlier_ratio"] = r.inlier_ratio;
}

// Voxelise + normals + align over the sweep's ten pairs. Args: voxel mm, k, kernel (0 none,
// 1 Huber, 2 Cauchy), robust scale mm, max correspondence distance mm, initial error (cm, and as
// many tenths of a degree: 30 = 0.3 m / 3 deg), the scale's annealing factor in percent, the
// coarse steps' stride.
void BM_Sweep(benchmark::State& state) {
  const PreprocessParams p = preprocess_params(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  Gicp gicp(gicp_params(state.range(2), state.range(3), state.range(4), state.range(6), state.range(7)));
  const double shift_m = static_cast<double>(state.range(5)) * 1e-2, angle_deg = static_cast<double>(state.range(5)) * 0.1;
  SweepErrors errors;
  double points = 0;
  sweep_pairs();  // cast before the clock starts
  for (auto _ : state) {
    errors = {};
    for (const SubmapPair& pair : sweep_pairs()) {
      const PreparedCloud t = preprocess(pair.target, p);
      const PreparedCloud s = preprocess(pair.source, p);
      errors.add(gicp.align(t, s, initial_guess(pair.T_target_source, shift_m, angle_deg)).T_target_source,
                 pair.T_target_source);
      points += static_cast<double>(t.size() + s.size());
    }
  }
  errors.report(state);
  state.counters["pts_per_pair"] = points / static_cast<double>(state.iterations() * static_cast<int>(sweep_pairs().size()));
}

// A BM_Sweep row: the library's defaults (GicpParams, PreprocessParams) but for the fields named.
struct SweepRow {
  std::int64_t voxel_mm = 100, k = 20, kernel = 2, scale_mm = 50, corr_mm = 1000, init = 30, anneal_pct = 10,
               coarse = 4;
};

void add_sweep_rows(benchmark::internal::Benchmark* b, std::initializer_list<SweepRow> rows) {
  for (const SweepRow& r : rows) b->Args({r.voxel_mm, r.k, r.kernel, r.scale_mm, r.corr_mm, r.init, r.anneal_pct, r.coarse});
}

// One sweep pair (arg: its number), defaults: its figures, and the time of normals + align.
void BM_SweepPair(benchmark::State& state) {
  const SubmapPair& pair = sweep_pairs()[static_cast<std::size_t>(state.range(0))];
  const std::vector<Eigen::Vector3f> target = voxel_downsample(pair.target, 0.1);
  const std::vector<Eigen::Vector3f> source = voxel_downsample(pair.source, 0.1);
  PreprocessParams p;
  p.voxel_size_m = 0.0;
  Gicp gicp;
  GicpResult r;
  for (auto _ : state) {
    r = gicp.align(preprocess(target, p), preprocess(source, p), initial_guess(pair.T_target_source));
    benchmark::DoNotOptimize(r.T_target_source);
  }
  report_error(state, r.T_target_source, pair.T_target_source);
  state.counters["t_s"] = pair.target_time_s;
  state.counters["revisit_s"] = pair.source_time_s;
  state.counters["revisit_m"] = pair.revisit_distance_m;
  state.counters["inlier_ratio"] = r.inlier_ratio;
  state.counters["target_pts"] = r.target_points;
  state.counters["source_pts"] = r.source_points;
}

// Align alone, on prepared clouds (a submap is prepared once and registered in many pairs).
// Args: voxel mm, neighbours kept for the search shortcut, k-d tree leaf size.
void BM_Align(benchmark::State& state) {
  const Fixture& f = fixture();
  PreprocessParams p = preprocess_params(static_cast<int>(state.range(0)), 20);
  p.graph_neighbours = static_cast<int>(state.range(1));
  p.leaf_size = static_cast<int>(state.range(2));
  const PreparedCloud t = preprocess(f.pair.target, p);
  const PreparedCloud s = preprocess(f.pair.source, p);
  Gicp gicp;
  GicpResult r;
  for (auto _ : state) {
    r = gicp.align(t, s, f.initial);
    benchmark::DoNotOptimize(r.T_target_source);
  }
  report(state, r.T_target_source, r.iterations, r.target_points, r.source_points);
  state.counters["inlier_ratio"] = r.inlier_ratio;
  state.counters["target_overlap"] = r.target_overlap;
  state.counters["fitness_mean"] = r.fitness_mean_m2;
  state.counters["min_eig_per_corr"] = r.min_eigenvalue / r.correspondences;
}

// Normals: the smallest eigenvector of each target point's 20-neighbour covariance, by Eigen's
// closed-form 3x3 solver (arg 1, what covariance.cpp uses) or its iterative one (arg 0); the
// counter is the largest angle between the two solvers' normals over the cloud.
void BM_NormalSolver(benchmark::State& state) {
  const auto& pts = voxelised(100)[0];
  const KdTree tree(pts);
  std::vector<Eigen::Matrix3d> covariances;
  std::vector<Neighbour> nn(20);
  for (const auto& q : pts) {
    if (tree.knn(q, 20, 1.0f, nn.data()) < 20) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& n : nn) mean += pts[static_cast<std::size_t>(n.index)].cast<double>();
    mean /= 20.0;
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (const auto& n : nn) {
      const Eigen::Vector3d d = pts[static_cast<std::size_t>(n.index)].cast<double>() - mean;
      c += d * d.transpose();
    }
    covariances.push_back(c);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  for (auto _ : state) {
    for (const auto& c : covariances) {
      if (state.range(0) == 1) {
        eig.computeDirect(c);
      } else {
        eig.compute(c);
      }
      benchmark::DoNotOptimize(eig.eigenvectors()(0, 0));
    }
  }
  double worst = 0.0;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> other;
  for (const auto& c : covariances) {
    eig.computeDirect(c);
    other.compute(c);
    worst = std::max(worst, std::acos(std::min(1.0, std::abs(eig.eigenvectors().col(0).dot(other.eigenvectors().col(0))))));
  }
  state.counters["max_angle_deg"] = worst / kDeg;
  time_per_item(state, "ns_per_point", covariances.size());
}

// The k-NN structure for covariances: k nearest within 1 m of every target point (arg 0: k,
// arg 1: leaf size) in the k-d tree, against core/registration's VoxelHash (0.5 m cells).
void BM_KnnKdTree(benchmark::State& state) {
  const auto& pts = voxelised(100)[0];
  const int k = static_cast<int>(state.range(0));
  std::vector<Neighbour> out(static_cast<std::size_t>(k));
  for (auto _ : state) {
    const KdTree tree(pts, static_cast<int>(state.range(1)));
    for (const std::int32_t i : tree.leaf_order())
      benchmark::DoNotOptimize(tree.knn(pts[static_cast<std::size_t>(i)], k, 1.0f, out.data()));
  }
  time_per_item(state, "ns_per_query", pts.size());
}

void BM_KnnVoxelHash(benchmark::State& state) {
  const auto& pts = voxelised(100)[0];
  const int k = static_cast<int>(state.range(0));
  registration::VoxelHashParams hp;
  hp.cell_size_m = 0.5;
  hp.min_point_spacing_m = 0.0;
  hp.max_points_per_cell = 1000;
  std::vector<Eigen::Vector3f> out(static_cast<std::size_t>(k));
  for (auto _ : state) {
    registration::VoxelHash hash(hp);
    hash.insert(pts);
    for (const auto& q : pts) benchmark::DoNotOptimize(hash.nearest(q, k, 1.0f, out.data()));
  }
  time_per_item(state, "ns_per_query", pts.size());
}

// Correspondence search: the nearest target point within 1 m of every source point at the initial
// guess (arg 0: 1 = with the hint of a search at a pose 1 mm / 0.01 deg away, as in late
// iterations; arg 1: leaf size), against the VoxelHash (1 m cells, k = 1).
void BM_NearestKdTree(benchmark::State& state) {
  const auto& clouds = voxelised(100);
  const KdTree tree(clouds[0], static_cast<int>(state.range(1)));
  const Pose3d& T = fixture().initial;
  const Pose3d T_near = T * Pose3d(so3_exp(Eigen::Vector3d(0.0, 0.0, 0.01 * kDeg)), Eigen::Vector3d(1e-3, 0.0, 0.0));
  std::vector<Eigen::Vector3f> q, q_near;
  for (const auto& p : clouds[1]) {
    q.push_back((T * p.cast<double>()).cast<float>());
    q_near.push_back((T_near * p.cast<double>()).cast<float>());
  }
  std::vector<std::int32_t> hint(q.size(), -1);
  if (state.range(0) == 1)
    for (std::size_t i = 0; i < q.size(); ++i) hint[i] = tree.nearest(q_near[i], 1.0f).index;
  for (auto _ : state)
    for (std::size_t i = 0; i < q.size(); ++i) benchmark::DoNotOptimize(tree.nearest(q[i], 1.0f, hint[i]));
  time_per_item(state, "ns_per_query", q.size());
}

void BM_NearestVoxelHash(benchmark::State& state) {
  const auto& clouds = voxelised(100);
  registration::VoxelHashParams hp;
  hp.cell_size_m = 1.0;
  hp.min_point_spacing_m = 0.0;
  hp.max_points_per_cell = 1000;
  registration::VoxelHash hash(hp);
  hash.insert(clouds[0]);
  const Pose3d& T = fixture().initial;
  std::vector<Eigen::Vector3f> q;
  for (const auto& p : clouds[1]) q.push_back((T * p.cast<double>()).cast<float>());
  Eigen::Vector3f out;
  for (auto _ : state)
    for (const auto& x : q) benchmark::DoNotOptimize(hash.nearest(x, 1, 1.0f, &out));
  time_per_item(state, "ns_per_query", q.size());
}

#ifdef ARMAP_WITH_PCL
using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

PclCloud::Ptr to_pcl(const std::vector<Eigen::Vector3f>& pts) {
  auto c = std::make_shared<PclCloud>();
  c->reserve(pts.size());
  for (const auto& p : pts) c->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return c;
}

// PCL 1.13's GICP: its kd-trees, covariances (k = 20, as ours) and BFGS-in-Gauss-Newton loop,
// 1 m correspondences as ours, its default convergence thresholds. Setting the inputs drops its
// trees and covariances, so each align computes them from the voxelised clouds, as BM_Pair does.
struct PclGicp {
  pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
  PclCloud aligned;
  PclGicp() {
    gicp.setMaxCorrespondenceDistance(1.0);
    gicp.setCorrespondenceRandomness(20);
  }
  Pose3d align(const PclCloud::Ptr& target, const PclCloud::Ptr& source, const Pose3d& initial) {
    gicp.setInputTarget(target);
    gicp.setInputSource(source);
    gicp.align(aligned, initial.matrix().cast<float>());
    const Eigen::Matrix4d T = gicp.getFinalTransformation().cast<double>();
    return Pose3d(Eigen::Matrix3d(T.topLeftCorner<3, 3>()), Eigen::Vector3d(T.topRightCorner<3, 1>()));
  }
};

void BM_PclGicp(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto& clouds = voxelised(static_cast<int>(state.range(0)));
  const PclCloud::Ptr target = to_pcl(clouds[0]);
  const PclCloud::Ptr source = to_pcl(clouds[1]);
  PclGicp pcl_gicp;
  Pose3d result;
  for (auto _ : state) result = pcl_gicp.align(target, source, f.initial);
  report(state, result, pcl_gicp.gicp.nr_iterations_, static_cast<int>(target->size()), static_cast<int>(source->size()));
  state.counters["converged"] = pcl_gicp.gicp.hasConverged() ? 1 : 0;
}

// PCL on the sweep's pairs, voxelised by us as for BM_Sweep.
void BM_PclSweep(benchmark::State& state) {
  const double voxel = static_cast<double>(state.range(0)) * 1e-3;
  PclGicp pcl_gicp;
  SweepErrors errors;
  sweep_pairs();
  for (auto _ : state) {
    errors = {};
    for (const SubmapPair& pair : sweep_pairs()) {
      const Pose3d result = pcl_gicp.align(to_pcl(voxel_downsample(pair.target, voxel)),
                                           to_pcl(voxel_downsample(pair.source, voxel)), initial_guess(pair.T_target_source));
      errors.add(result, pair.T_target_source);
    }
  }
  errors.report(state);
}

void BM_PclSweepPair(benchmark::State& state) {
  const SubmapPair& pair = sweep_pairs()[static_cast<std::size_t>(state.range(0))];
  const PclCloud::Ptr target = to_pcl(voxel_downsample(pair.target, 0.1));
  const PclCloud::Ptr source = to_pcl(voxel_downsample(pair.source, 0.1));
  PclGicp pcl_gicp;
  Pose3d result;
  for (auto _ : state) result = pcl_gicp.align(target, source, initial_guess(pair.T_target_source));
  report_error(state, result, pair.T_target_source);
}

void BM_PclVoxelGrid(benchmark::State& state) {
  const Fixture& f = fixture();
  const PclCloud::Ptr target = to_pcl(f.pair.target);
  const PclCloud::Ptr source = to_pcl(f.pair.source);
  const auto leaf = static_cast<float>(static_cast<double>(state.range(0)) * 1e-3);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(leaf, leaf, leaf);
  PclCloud out;
  for (auto _ : state) {
    for (const auto& c : {target, source}) {
      grid.setInputCloud(c);
      grid.filter(out);
      benchmark::DoNotOptimize(out.size());
    }
  }
}
#endif

}  // namespace

BENCHMARK(BM_Preprocess)->ArgNames({"voxel_mm", "k"})->Args({100, 20})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Voxelise)->ArgName("voxel_mm")->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Align)
    ->ArgNames({"voxel_mm", "graph_k", "leaf"})
    ->Args({100, 10, 16})  // the defaults
    ->Args({100, 0, 16})   // neighbours kept for the search shortcut
    ->Args({100, 6, 16})
    ->Args({100, 16, 16})
    ->Args({100, 20, 16})
    ->Args({100, 10, 4})  // leaf size
    ->Args({100, 10, 8})
    ->Args({100, 10, 32})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pair)
    ->ArgNames({"voxel_mm", "k", "kernel", "scale_mm"})
    ->Args({100, 20, 2, 50})  // the defaults
    ->Args({100, 20, 0, 50})  // no kernel, as PCL
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sweep)
    ->ArgNames({"voxel_mm", "k", "kernel", "scale_mm", "corr_mm", "init", "anneal_pct", "coarse"})
    ->Apply([](benchmark::internal::Benchmark* b) {
      add_sweep_rows(b, {
                            {},                         // the defaults
                            {.kernel = 0},              // kernel and scale
                            {.kernel = 1, .scale_mm = 20},
                            {.kernel = 1},
                            {.kernel = 1, .scale_mm = 100},
                            {.scale_mm = 20},
                            {.scale_mm = 30},
                            {.scale_mm = 100},
                            {.scale_mm = 200},
                            {.k = 10},  // neighbours for the covariances
                            {.k = 15},
                            {.k = 30},
                            {.voxel_mm = 50},  // voxel size
                            {.voxel_mm = 150},
                            {.voxel_mm = 200},
                            {.voxel_mm = 250},
                            {.kernel = 0, .corr_mm = 500},  // correspondence distance
                            {.corr_mm = 500},
                            {.corr_mm = 2000},
                            {.init = 50},  // initial error: 0.5 m / 5 deg, 1 m / 10 deg, 1.5 m / 15 deg
                            {.kernel = 0, .init = 50},
                            {.scale_mm = 20, .init = 50},
                            {.init = 100},
                            {.kernel = 0, .init = 100},
                            {.scale_mm = 20, .init = 100},
                            {.scale_mm = 30, .init = 100},
                            {.init = 150},
                            {.kernel = 0, .init = 150},
                            {.scale_mm = 20, .init = 150},
                            {.anneal_pct = 0},  // no annealing
                            {.init = 100, .anneal_pct = 0},
                            {.init = 150, .anneal_pct = 0},
                            {.scale_mm = 20, .anneal_pct = 0},
                            {.scale_mm = 20, .init = 150, .anneal_pct = 0},
                            {.coarse = 1},  // coarse steps' stride
                            {.init = 150, .coarse = 1},
                            {.coarse = 8},
                            {.init = 150, .coarse = 8},
                        });
    })
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NormalSolver)->ArgName("direct")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SweepPair)->ArgName("pair")->DenseRange(0, kSweepPairs - 1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KnnKdTree)
    ->ArgNames({"k", "leaf"})
    ->Args({20, 4})
    ->Args({20, 8})
    ->Args({20, 16})
    ->Args({20, 32})
    ->Args({10, 16})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KnnVoxelHash)->ArgName("k")->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NearestKdTree)
    ->ArgNames({"hint", "leaf"})
    ->Args({0, 8})
    ->Args({0, 16})
    ->Args({0, 32})
    ->Args({1, 16})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NearestVoxelHash)->Unit(benchmark::kMillisecond);
#ifdef ARMAP_WITH_PCL
BENCHMARK(BM_PclGicp)->ArgName("voxel_mm")->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclSweep)->ArgName("voxel_mm")->Arg(100)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclSweepPair)->ArgName("pair")->DenseRange(0, kSweepPairs - 1)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclVoxelGrid)->ArgName("voxel_mm")->Arg(100)->Unit(benchmark::kMillisecond);
#endif

}  // namespace armap::gicp::bench

BENCHMARK_MAIN();
