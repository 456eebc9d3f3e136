// Measures the scan-to-map registration alone on a simulated bundle: every sweep is de-skewed with
// the simulator's true motion and true mounts, registered from the true pose (or from the true pose
// moved along the walk), and put into the map at its true pose. What remains is the error the
// registration and the map representation make by themselves: a mean along-track error per sweep
// is a bias that the odometry integrates (0.5 mm per 12 cm sweep is 0.4 % of the distance walked).
//   odometry_oracle --bundle DIR [--seconds S] [--lidars MASK] [--start-offset M] [--nominal-mounts]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "armap/config/rig_config.hpp"
#include "armap/bundle_input/bundle_sensor_reader.hpp"
#include "armap/features/feature_extractor.hpp"
#include "armap/features/feature_scoring.hpp"
#include "armap/io/tum.hpp"
#include "armap/odometry/odometry_front_end.hpp"
#include "armap/registration/feature_map.hpp"
#include "armap/registration/feature_matcher.hpp"
#include "armap/registration/robust_kernel.hpp"
#include "armap/registration/scan_to_map.hpp"

namespace {

using armap::Pose3d;

struct Options {
  std::string bundle;
  double seconds = 1e9;
  std::uint32_t lidar_mask = 3;
  double start_offset_m = 0.0;
  bool nominal_mounts = false;
  double planar_voxel_m = -1, robust_m = -1, plane_max_m = -1;
  int neighbours = -1;
  bool no_edges = false, no_planars = false;
  bool verbose = false;
};

// At the true pose, what every planar match says about the along-track position: its share of
// the information (sum of w J^2) and of the pull (sum of w J r; a nonzero sum is a bias), by the
// kind of surface its fitted normal says it lies on.
struct PullByKind {
  const char* name;
  double info = 0, pull = 0;
  int matches = 0;
};

struct Stats {
  double sum = 0, sum_sq = 0;
  int n = 0;
  void add(double v) {
    sum += v;
    sum_sq += v * v;
    ++n;
  }
  double mean() const { return n ? sum / n : 0; }
  double std() const { return n ? std::sqrt(std::max(0.0, sum_sq / n - mean() * mean())) : 0; }
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--bundle") o.bundle = next();
    else if (a == "--seconds") o.seconds = std::stod(next());
    else if (a == "--lidars") o.lidar_mask = static_cast<std::uint32_t>(std::stoul(next()));
    else if (a == "--start-offset") o.start_offset_m = std::stod(next());
    else if (a == "--nominal-mounts") o.nominal_mounts = true;
    else if (a == "--planar-voxel") o.planar_voxel_m = std::stod(next());
    else if (a == "--robust") o.robust_m = std::stod(next());
    else if (a == "--k") o.neighbours = std::stoi(next());
    else if (a == "--plane-max") o.plane_max_m = std::stod(next());
    else if (a == "--no-edges") o.no_edges = true;
    else if (a == "--verbose") o.verbose = true;
    else if (a == "--no-planars") o.no_planars = true;
    else throw std::runtime_error("unknown argument " + a);
  }
  if (o.bundle.empty()) throw std::runtime_error("--bundle DIR is required");
  return o;
}

int run(const Options& o) {
  armap::bundle_input::BundleSensorReader reader(o.bundle);
  const armap::config::RigConfig rig =
      o.nominal_mounts ? reader.rig() : armap::config::load_rig_config(o.bundle + "/ground_truth/extrinsics.yaml");
  const std::vector<armap::io::TumPose> truth_poses = armap::io::read_tum(o.bundle + "/ground_truth/trajectory.tum");
  if (truth_poses.empty()) throw std::runtime_error("no ground-truth poses in " + o.bundle);
  const double truth_begin_s = truth_poses.front().t_s, truth_end_s = truth_poses.back().t_s;
  const armap::features::PoseTimeline truth(truth_poses);
  // Outside its span the truth is held at its first or last pose (a recording's first rotation
  // starts a little before it).
  auto truth_at = [&](double t_s) {
    Pose3d T;
    truth.at(std::clamp(t_s, truth_begin_s, truth_end_s), T);
    return T;
  };
  armap::odometry::OdometryParams params;
  if (o.planar_voxel_m > 0) params.map.planar_voxel_m = o.planar_voxel_m;
  if (o.robust_m > 0) params.registration.robust_scale_m = o.robust_m;
  if (o.neighbours > 0) params.registration.match.neighbours = o.neighbours;
  if (o.plane_max_m > 0) params.registration.match.plane_max_distance_m = o.plane_max_m;
  armap::registration::FeatureMatcher matcher(params.registration.match);
  PullByKind kinds[4] = {{"facing (n along track)"}, {"wall (n across)"}, {"floor/ceiling"}, {"oblique"}};
  armap::features::FeatureExtractor extractor(params.features);
  armap::registration::FeatureMap map(params.map);
  armap::registration::ScanToMapRegistration registration(params.registration);
  const armap::TstUs rotation_period_us = armap::odometry::rotation_period_us(rig);
  armap::odometry::SweepAssembler assembler(static_cast<int>(rig.lidars.size()), rotation_period_us);

  Stats along, lateral, vertical, yaw_deg, along_degenerate;
  int sweeps = 0, degenerate = 0;
  double first_s = -1;
  armap::features::ScanFeatures features;
  std::vector<Eigen::Vector3f> edges, planars;

  auto process = [&](const armap::odometry::Sweep& sweep) {
    const double ref_s = armap::tst_to_seconds(sweep.reference_tst_us);
    if (first_s < 0) first_s = ref_s;
    const Pose3d T_ref = truth_at(ref_s);
    const Pose3d T_ref_inv = T_ref.inverse();
    edges.clear();
    planars.clear();
    for (const armap::Scan& scan : sweep.scans) {
      if (((o.lidar_mask >> scan.lidar_id) & 1u) == 0) continue;
      extractor.extract(scan, features);
      const Pose3d& T_base_lidar = rig.lidars[scan.lidar_id].T_base_lidar;
      auto deskew = [&](const std::vector<armap::LidarPoint>& in, std::vector<Eigen::Vector3f>& out) {
        for (const auto& p : in) {
          const double t_s = armap::tst_to_seconds(scan.stamp_tst_us) + p.dt_ns * 1e-9;
          const Pose3d T = T_ref_inv * truth_at(t_s) * T_base_lidar;
          out.push_back((T.rotation_matrix() * Eigen::Vector3d(p.x, p.y, p.z) + T.translation()).cast<float>());
        }
      };
      deskew(features.edges, edges);
      deskew(features.planars, planars);
    }
    const Eigen::Vector3d ahead = truth_at(ref_s + 0.05).translation() - truth_at(ref_s - 0.05).translation();
    if (!map.empty()) {
      Eigen::Vector3d dir(ahead.x(), ahead.y(), 0.0);
      const bool moving = dir.norm() > 0.05;  // > 0.5 m/s
      dir = moving ? dir.normalized() : Eigen::Vector3d::UnitX();
      const Pose3d init(T_ref.rotation(), T_ref.translation() + o.start_offset_m * dir);
      PullByKind sweep_kinds[4] = {{"f"}, {"w"}, {"c"}, {"o"}};
      if (moving) {
        const auto& rp = params.registration;
        const Eigen::Matrix3d R = T_ref.rotation_matrix();
        for (const auto& pb : planars) {
          const Eigen::Vector3d q = R * pb.cast<double>() + T_ref.translation();
          const auto plane = matcher.match(map, armap::FeatureKind::kPlanar, q.cast<float>());
          if (!plane) continue;
          const Eigen::Vector3d normal = plane->axes[0];
          const double r = normal.dot(q - plane->point);
          const double w = armap::registration::robust_weight(rp.kernel, std::abs(r), rp.robust_scale_m);
          const double j = normal.dot(dir);
          const double nz = std::abs(normal.z());
          const int kind = std::abs(j) > 0.7 ? 0 : nz > 0.7 ? 2 : std::abs(j) < 0.2 && nz < 0.2 ? 1 : 3;
          sweep_kinds[kind].info += w * j * j;
          sweep_kinds[kind].pull += w * j * r;
          ++sweep_kinds[kind].matches;
        }
      }
      const std::vector<Eigen::Vector3f> none;
      const auto result =
          registration.align(map, o.no_edges ? none : edges, o.no_planars ? none : planars, init);
      const Eigen::Vector3d e = result.T_map_base.translation() - T_ref.translation();
      const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(dir);
      for (int k = 0; k < 4; ++k) {
        kinds[k].info += sweep_kinds[k].info;
        kinds[k].pull += sweep_kinds[k].pull;
        kinds[k].matches += sweep_kinds[k].matches;
      }
      if (moving && o.verbose) {
        std::printf("t %6.2f along %+7.2f mm  min eig %.4f  | facing n %4d info %6.1f pull/info %+6.2f mm | walls n %4d "
                    "info %5.1f pull/info %+6.2f | oblique info %5.1f pull/info %+6.2f | edges %d\n",
                    ref_s - first_s, 1e3 * e.dot(dir), result.eigenvalues(0), sweep_kinds[0].matches,
                    sweep_kinds[0].info, 1e3 * sweep_kinds[0].pull / std::max(1e-9, sweep_kinds[0].info),
                    sweep_kinds[1].matches, sweep_kinds[1].info,
                    1e3 * sweep_kinds[1].pull / std::max(1e-9, sweep_kinds[1].info), sweep_kinds[3].info,
                    1e3 * sweep_kinds[3].pull / std::max(1e-9, sweep_kinds[3].info), result.edge_matches);
      }
      if (moving) {
        along.add(e.dot(dir));
        lateral.add(e.dot(side));
        vertical.add(e.z());
        const Eigen::Vector3d r = armap::so3_log(T_ref.rotation().conjugate() * result.T_map_base.rotation());
        yaw_deg.add(r.z() * 180.0 / std::numbers::pi);
        if (result.degenerate) along_degenerate.add(e.dot(dir));
      }
      degenerate += result.degenerate ? 1 : 0;
    }
    std::vector<Eigen::Vector3f> edges_map(edges.size()), planars_map(planars.size());
    const Eigen::Matrix3f R = T_ref.rotation_matrix().cast<float>();
    const Eigen::Vector3f t = T_ref.translation().cast<float>();
    for (std::size_t i = 0; i < edges.size(); ++i) edges_map[i] = R * edges[i] + t;
    for (std::size_t i = 0; i < planars.size(); ++i) planars_map[i] = R * planars[i] + t;
    map.insert(armap::FeatureKind::kEdge, edges_map);
    map.insert(armap::FeatureKind::kPlanar, planars_map);
    map.crop(T_ref.translation());
    ++sweeps;
    return ref_s - first_s < o.seconds;
  };

  armap::bundle_input::SensorEvent event;
  armap::odometry::Sweep sweep;
  bool go = true;
  while (go && reader.next(event)) {
    if (event.kind != armap::bundle_input::SensorEvent::Kind::kScan) continue;
    assembler.add(std::move(event.scan));
    while (go && assembler.pop(sweep)) {
      if (armap::odometry::under_half_a_turn(sweep, rotation_period_us)) continue;
      go = process(sweep);
    }
  }
  std::printf("sweeps %d (degenerate %d), moving %d\n", sweeps, degenerate, along.n);
  std::printf("along-track  mean %+.3f mm  std %.3f mm   (degenerate sweeps: mean %+.3f mm, n %d)\n",
              1e3 * along.mean(), 1e3 * along.std(), 1e3 * along_degenerate.mean(), along_degenerate.n);
  std::printf("lateral      mean %+.3f mm  std %.3f mm\n", 1e3 * lateral.mean(), 1e3 * lateral.std());
  std::printf("vertical     mean %+.3f mm  std %.3f mm\n", 1e3 * vertical.mean(), 1e3 * vertical.std());
  std::printf("yaw          mean %+.4f deg std %.4f deg\n", yaw_deg.mean(), yaw_deg.std());
  std::printf("planar matches at the true pose, along-track (per moving sweep):\n");
  for (const auto& k : kinds) {
    std::printf("  %-24s matches %7.1f  info %8.3f  pull %+9.5f  (pull/info %+.2f mm)\n", k.name,
                static_cast<double>(k.matches) / std::max(1, along.n), k.info / std::max(1, along.n),
                k.pull / std::max(1, along.n), k.info > 0 ? 1e3 * k.pull / k.info : 0.0);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "odometry_oracle: %s\n", e.what());
    return 1;
  }
}
