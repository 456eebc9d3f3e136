// Map fusion policies side by side on one simulated bundle and its odometry run:
//   stable_map_eval BUNDLE ODOM_DIR [--poses odometry|truth] [--d 0.05] [--only a,b] [--json FILE]
// Fuses ODOM_DIR/scans/*.pcd (de-skewed, base frame at the sweep's stamp) with the odometry's poses
// (aligned SE(3) onto the ground truth, so the map frames agree) or with the ground-truth poses at
// the same stamps (pose error then removed, the odometry's de-skew kept), with every variant, and
// scores each against BUNDLE/ground_truth (core/stable_map/map_eval.hpp). Rays start at each
// lidar's mount (ground_truth/extrinsics.yaml) moved with the pose at the point's own time.
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armap/config/rig_config.hpp"
#include "armap/eval/association.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/eval/umeyama.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/ply.hpp"
#include "armap/stable_map/map_eval.hpp"
#include "armap/stable_map/map_fusion.hpp"
#include "armap/types/time.hpp"

namespace fs = std::filesystem;
using namespace armap;
using namespace armap::stable_map;

namespace {

struct Options {
  std::string bundle, odom, json;
  bool truth_poses = false;
  double d_m = 0.05;
  float floor_z = 0.0f;  // for the lost-points diagnostic
  std::vector<std::string> only;
};

struct Variant {
  std::string name;
  FusionParams params;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  auto add = [&](std::string name, auto&& edit) {
    FusionParams p;
    p.free_space = false;
    edit(p);
    v.push_back({std::move(name), p});
  };
  add("stitch", [](FusionParams& p) { p.policy = Policy::kStitch; });
  add("stitch-1cm", [](FusionParams& p) { p.policy = Policy::kStitch; p.stitch_grid_m = 0.01; });
  add("loam-5cm", [](FusionParams& p) { p.policy = Policy::kLoam; });
  for (std::uint32_t tau : {1u, 3u, 10u}) {
    add("stable-pts-t" + std::to_string(tau), [&](FusionParams& p) { p.count_unit = CountUnit::kPoints; p.tau = tau; });
  }
  for (std::uint32_t tau : {1u, 2u, 4u}) {
    add("stable-scans-t" + std::to_string(tau), [&](FusionParams& p) { p.count_unit = CountUnit::kScans; p.tau = tau; });
  }
  // Free-space evidence: tau, free_min_scans, free_margin_m, free_radius_m.
  struct Free {
    std::uint32_t tau, fmin;
    double margin, radius;
    bool inflate;
    std::uint32_t ray_every;
  };
  for (const Free f : {Free{0, 2, 1.0, 0.025, false, 1}, Free{0, 2, 1.0, 0.025, true, 1}, Free{0, 1, 1.0, 0.025, true, 1},
                       Free{0, 2, 0.5, 0.0, true, 1}, Free{0, 1, 0.5, 0.0, true, 1}, Free{0, 1, 0.5, 0.0, true, 2},
                       Free{1, 1, 0.5, 0.0, true, 1}, Free{2, 2, 1.0, 0.025, true, 1}}) {
    char name[80];
    std::snprintf(name, sizeof name, "free-t%u-f%u-m%.1f-r%.3f%s-e%u", f.tau, f.fmin, f.margin, f.radius,
                  f.inflate ? "-inf" : "", f.ray_every);
    add(name, [&](FusionParams& p) {
      p.count_unit = CountUnit::kScans;
      p.tau = f.tau;
      p.free_space = true;
      p.free_min_scans = f.fmin;
      p.free_margin_m = f.margin;
      p.free_radius_m = f.radius;
      p.free_inflate = f.inflate;
      p.ray_every = f.ray_every;
    });
  }
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--poses") {
      const std::string v = value();
      if (v != "odometry" && v != "truth") throw std::runtime_error("--poses: odometry or truth");
      o.truth_poses = v == "truth";
    } else if (a == "--d") {
      o.d_m = std::stod(value());
    } else if (a == "--floor-z") {
      o.floor_z = std::stof(value());
    } else if (a == "--json") {
      o.json = value();
    } else if (a == "--only") {
      std::stringstream ss(value());
      for (std::string s; std::getline(ss, s, ',');) o.only.push_back(s);
    } else if (!a.empty() && a[0] == '-') {
      throw std::runtime_error("unknown option " + a);
    } else {
      pos.push_back(a);
    }
  }
  if (pos.size() != 2) throw std::runtime_error("usage: stable_map_eval BUNDLE ODOM_DIR [--poses odometry|truth] [--d M] [--only A,B] [--json FILE]");
  o.bundle = pos[0];
  o.odom = pos[1];
  return o;
}

Pose3d pose_at(const std::vector<eval::StampedPose>& traj, double t) {
  auto it = std::lower_bound(traj.begin(), traj.end(), t, [](const eval::StampedPose& p, double x) { return p.t_s < x; });
  if (it == traj.begin()) return traj.front().pose;
  if (it == traj.end()) return traj.back().pose;
  const auto& b = *it;
  const auto& a = *(it - 1);
  return interpolate(a.pose, b.pose, (t - a.t_s) / (b.t_s - a.t_s));
}

struct Scan {
  std::vector<Eigen::Vector3f> points, origins;
  std::vector<double> t_s;
};

// Scans in map frame, one at a time.
class ScanSource {
 public:
  explicit ScanSource(const Options& o) {
    const std::string tum = eval::complete_trajectory_path(o.odom + "/trajectory.tum");
    std::vector<eval::StampedPose> odom = eval::load_tum_trajectory(tum);
    const std::vector<eval::StampedPose> truth = eval::load_tum_trajectory(o.bundle + "/ground_truth/trajectory.tum");
    if (o.truth_poses) {
      for (auto& p : odom) p.pose = pose_at(truth, p.t_s);
    } else {
      const auto pairs = eval::associate(odom, truth);
      const eval::Alignment a = eval::align_pairs(pairs, eval::AlignMode::kSE3);
      for (auto& p : odom) p.pose = eval::apply(a, p.pose);
    }
    poses_ = std::move(odom);
    const config::RigConfig rig = config::load_rig_config(o.bundle + "/ground_truth/extrinsics.yaml");
    for (const auto& l : rig.lidars) mounts_.push_back(l.T_base_lidar.translation());
    for (const auto& e : fs::directory_iterator(o.odom + "/scans")) {
      const std::string n = e.path().filename().string();
      if (n.size() == 10 && n.ends_with(".pcd")) numbers_.push_back(std::stoul(n.substr(0, 6)));
    }
    std::sort(numbers_.begin(), numbers_.end());
    dir_ = o.odom + "/scans/";
  }
  std::size_t size() const { return numbers_.size(); }

  Scan load(std::size_t k) const {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.pcd", numbers_[k]);
    const io::PointCloud c = io::read_pcd(dir_ + name);
    const std::size_t n = numbers_[k];
    if (n >= poses_.size()) throw std::runtime_error(std::string(name) + " has no pose");
    const Pose3d T = poses_[n].pose;
    const double t0 = poses_[n].t_s;
    Scan s;
    s.points.reserve(c.size());
    const Eigen::Matrix3f R = T.rotation_matrix().cast<float>();
    const Eigen::Vector3f tr = T.translation().cast<float>();
    // Sensor origins every 10 ms of the sweep (the pose between sweeps interpolated).
    std::vector<std::vector<Eigen::Vector3f>> table(mounts_.size());
    constexpr double kStep = 0.01;
    constexpr int kHalf = 15;
    for (std::size_t l = 0; l < mounts_.size(); ++l) {
      for (int i = -kHalf; i <= kHalf; ++i) table[l].push_back((pose_at(poses_, t0 + i * kStep) * mounts_[l]).cast<float>());
    }
    for (std::size_t i = 0; i < c.size(); ++i) {
      s.points.push_back(R * c.points[i] + tr);
      const double dt = c.time_s.empty() ? 0.0 : c.time_s[i];
      s.t_s.push_back(t0 + dt);
      const std::size_t lidar = c.ring.empty() ? 0 : std::min<std::size_t>(c.ring[i] / 16, mounts_.size() - 1);
      const int slot = std::clamp(static_cast<int>(std::lround(dt / kStep)), -kHalf, kHalf) + kHalf;
      s.origins.push_back(table[lidar][static_cast<std::size_t>(slot)]);
    }
    return s;
  }

 private:
  std::vector<eval::StampedPose> poses_;
  std::vector<Eigen::Vector3d> mounts_;
  std::vector<std::size_t> numbers_;
  std::string dir_;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run(const Options& o) {
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<Variant> vs;
  for (auto& v : variants()) {
    if (o.only.empty() || std::find(o.only.begin(), o.only.end(), v.name) != o.only.end() || v.name == "stitch-1cm") vs.push_back(v);
  }
  std::vector<MapFusion> maps;
  for (const auto& v : vs) maps.emplace_back(v.params);
  std::vector<double> fuse_s(vs.size(), 0.0);
  const ScanSource source(o);
  for (std::size_t k = 0; k < source.size(); ++k) {
    const Scan s = source.load(k);
    for (std::size_t m = 0; m < maps.size(); ++m) {
      const auto t0 = std::chrono::steady_clock::now();
      maps[m].add_scan(s.points, s.origins);
      fuse_s[m] += seconds_since(t0);
    }
  }
  std::fprintf(stderr, "fused %zu scans in %.1f s\n", source.size(), seconds_since(t_start));
  const io::PointCloud gt = io::read_ply(o.bundle + "/ground_truth/map.ply");
  const MapLabeler labeler(gt.points, load_person_tracks(o.bundle + "/ground_truth/dynamic.jsonl"), o.d_m);
  std::vector<MapScore> scores(vs.size());
  std::vector<std::array<std::size_t, 3>> lost_by_height(vs.size(), {0, 0, 0});  // floor, between, ceiling
  const float floor_z = o.floor_z;
  std::size_t stitch_ghosts = 0, stitch_static = 0, stitch_noise = 0, stitch_points = 0;
  for (std::size_t k = 0; k < source.size(); ++k) {
    const Scan s = source.load(k);
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      if (!acceptable_point(s.points[i])) continue;
      const Label l = labeler.label_at(s.points[i], s.t_s[i]);
      const Label swept = l == Label::kStatic ? l : labeler.label_swept(s.points[i]);
      ++stitch_points;
      stitch_static += swept == Label::kStatic;
      stitch_ghosts += swept == Label::kDynamic;
      stitch_noise += swept == Label::kNoise;
      for (std::size_t m = 0; m < maps.size(); ++m) {
        const bool kept = maps[m].keeps(s.points[i]);
        tally_stitched(scores[m], l, kept);
        if (l == Label::kStatic && !kept) {
          const float z = s.points[i].z() - floor_z;
          lost_by_height[m][z < 0.15f ? 0 : z < 2.5f ? 1 : 2]++;
        }
      }
    }
  }
  std::fprintf(stderr, "labelled in %.1f s\n", seconds_since(t_start));
  std::size_t fine = 0;
  for (std::size_t m = 0; m < vs.size(); ++m) fine = vs[m].name == "stitch-1cm" ? m : fine;
  std::vector<Eigen::Vector3f> fine_pts;
  for (const MapPoint& p : maps[fine].output()) fine_pts.push_back(p.p);
  const PointGrid visible(fine_pts, o.d_m);
  nlohmann::json j;
  j["bundle"] = o.bundle;
  j["odom"] = o.odom;
  j["poses"] = o.truth_poses ? "truth" : "odometry";
  j["d_m"] = o.d_m;
  j["scans"] = source.size();
  std::printf("%-28s %10s %8s %8s %8s %8s %8s %9s %8s %8s\n", "variant", "points", "SA%", "DA%", "AA%", "ghost%",
              "cover%", "voxels", "MB", "ms/scan");
  for (std::size_t m = 0; m < vs.size(); ++m) {
    MapScore& sc = scores[m];
    if (vs[m].name == "stitch") {
      sc.output_points = stitch_points;
      sc.output_static = stitch_static;
      sc.output_ghost = stitch_ghosts;
      sc.output_noise = stitch_noise;
      tally_coverage(sc, gt.points, visible, visible, labeler.d());
    } else {
      const std::vector<MapPoint> out = maps[m].output();
      tally_output(sc, labeler, out);
      std::vector<Eigen::Vector3f> pts;
      pts.reserve(out.size());
      for (const MapPoint& p : out) pts.push_back(p.p);
      tally_coverage(sc, gt.points, visible, PointGrid(pts, o.d_m), labeler.d());
    }
    const double ms = 1e3 * fuse_s[m] / static_cast<double>(std::max<std::size_t>(1, source.size()));
    const double mb = static_cast<double>(maps[m].bytes()) / 1e6;
    std::printf("%-28s %10zu %8.3f %8.3f %8.3f %8.3f %8.3f %9zu %8.1f %8.2f\n", vs[m].name.c_str(), sc.output_points,
                100 * sc.sa(), 100 * sc.da(), 100 * sc.aa(), 100 * sc.ghost_share(), 100 * sc.coverage(), maps[m].voxels(),
                mb, ms);
    std::fprintf(stderr, "%-28s static points lost near the floor %zu, between %zu, near the ceiling %zu\n",
                 vs[m].name.c_str(), lost_by_height[m][0], lost_by_height[m][1], lost_by_height[m][2]);
    j["variants"].push_back({{"name", vs[m].name},
                             {"points", sc.output_points},
                             {"sa", sc.sa()},
                             {"da", sc.da()},
                             {"aa", sc.aa()},
                             {"ghost_share", sc.ghost_share()},
                             {"coverage", sc.coverage()},
                             {"stitched_static", sc.stitched_static},
                             {"stitched_dynamic", sc.stitched_dynamic},
                             {"stitched_noise", sc.stitched_noise},
                             {"kept_static", sc.kept_static},
                             {"kept_dynamic", sc.kept_dynamic},
                             {"output_ghost", sc.output_ghost},
                             {"output_noise", sc.output_noise},
                             {"voxels", maps[m].voxels()},
                             {"bytes", maps[m].bytes()},
                             {"ms_per_scan", ms},
                             {"rays", maps[m].stats().rays_cast},
                             {"ray_steps", maps[m].stats().ray_steps}});
  }
  std::fprintf(stderr, "done in %.1f s\n", seconds_since(t_start));
  if (!o.json.empty()) std::ofstream(o.json) << j.dump(1) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stable_map_eval: %s\n", e.what());
    return 1;
  }
}
