// Map fusion policies side by side on one simulated bundle and its odometry run:
//   stable_map_eval BUNDLE ODOM_DIR [--poses odometry|truth] [--d 0.05] [--near 20] [--scans N]
//                   [--fuse-only] [--only a,b] [--json FILE]
// Fuses ODOM_DIR/scans/*.pcd (de-skewed, base frame at the sweep's stamp) with the odometry's poses
// (aligned SE(3) onto the ground truth, so the map frames agree) or with the ground-truth poses at
// the same stamps (pose error then removed, the odometry's de-skew kept), with every variant, and
// scores each against BUNDLE/ground_truth (core/stable_map/map_eval.hpp). Rays start at each
// lidar's mount in the odometry's base frame (the manifest's rig) moved with the pose at the
// point's own time. Variant names are parsed (parse_variant), so --only takes any combination.
//
// The odometry's base frame is not the simulator's: it is defined by the horizontal lidar's
// nominal mount (the manifest's rig), the truth's by the true one (ground_truth/extrinsics.yaml,
// 0.1-0.2 deg and ~1 cm away). "truth" therefore places a scan with T_true * M_h * N_h^-1 (M, N:
// the true and nominal T_base_lidar of the horizontal lidar); with T_true alone every scan is
// rotated by the mounting error about the base, differently as the heading turns, and the map is
// blurred by centimetres at range (the "SA lower with true poses" of the first measurement).
#include <array>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armap/bundle/manifest.hpp"
#include "armap/config/rig_config.hpp"
#include "armap/eval/association.hpp"
#include "armap/eval/trajectory.hpp"
#include "armap/eval/umeyama.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/ply.hpp"
#include "armap/stable_map/map_eval.hpp"
#include "armap/stable_map/map_fusion.hpp"
#include "armap/types/time.hpp"
#include "pcl_outlier_filter.hpp"

namespace fs = std::filesystem;
using namespace armap;
using namespace armap::stable_map;
using armap::bench::have_pcl;
using armap::bench::pcl_statistical_inliers;

namespace {

struct Options {
  std::string bundle, odom, json;
  bool truth_poses = false;
  double d_m = 0.05;
  std::size_t max_scans = 0;  // --scans: only the first N (0: all), for quick timing
  bool fuse_only = false;     // --fuse-only: time the fusion, no scores (a long walk's cost and memory)
  double near_m = 20.0;  // the range-limited definition of the walk-visible surface
  std::vector<std::string> only;
};

struct Variant {
  std::string name;
  FusionParams params;
  bool pcl_sor = false;  // "+sor": PCL's statistical outlier removal on the output
};

// stitch | stitch-1cm | loam | stable-{pts|scans}-tN | free-tN-fF-mM[pP]-rR[-inf]-eE-sS, then an
// optional "+sup" (surface support at FusionParams' defaults; without it none) and "+sor". free: counting scans, tau N, free_min_scans F, margin M m (plus P m per m of
// ray), radius R m (0: the whole voxel), inflation, a ray every E points from every S-th scan.
Variant parse_variant(const std::string& full) {
  Variant v;
  v.name = full;
  std::string name = full;
  if (name.ends_with("+sor")) {
    v.pcl_sor = true;
    name.resize(name.size() - 4);
  }
  FusionParams& p = v.params;
  p.free_space = false;
  if (name.ends_with("+sup")) {
    name.resize(name.size() - 4);
  } else {
    p.support_radius_voxels = 0;  // the paper's rule alone
  }
  std::vector<std::string> tok;
  std::stringstream ss(name);
  for (std::string t; std::getline(ss, t, '-');) tok.push_back(t);
  auto bad = [&]() { return std::runtime_error("variant " + full + ": not stitch[-1cm], loam, stable-pts|scans-tN or free-tN-fF-mM-rR[-inf]-eE-sS"); };
  auto num = [&](const std::string& t, char c) {
    if (t.size() < 2 || t[0] != c) throw bad();
    return std::stod(t.substr(1));
  };
  if (tok.empty()) throw bad();
  if (tok[0] == "stitch") {
    p.policy = Policy::kStitch;
    if (tok.size() == 2 && tok[1] == "1cm") p.stitch_grid_m = 0.01;
    else if (tok.size() != 1) throw bad();
  } else if (tok[0] == "loam") {
    p.policy = Policy::kLoam;
    if (tok.size() > 2) throw bad();
  } else if (tok[0] == "stable" && tok.size() == 3) {
    p.count_unit = tok[1] == "pts" ? CountUnit::kPoints : tok[1] == "scans" ? CountUnit::kScans : throw bad();
    p.tau = static_cast<std::uint32_t>(num(tok[2], 't'));
  } else if (tok[0] == "free" && (tok.size() == 7 || tok.size() == 8)) {
    p.count_unit = CountUnit::kScans;
    p.free_space = true;
    p.tau = static_cast<std::uint32_t>(num(tok[1], 't'));
    p.free_min_scans = static_cast<std::uint32_t>(num(tok[2], 'f'));
    const std::size_t plus = tok[3].find('p');  // mA or mApB: A m plus B m per m of ray
    p.free_margin_m = num(tok[3].substr(0, plus), 'm');
    if (plus != std::string::npos) p.free_margin_per_m = std::stod(tok[3].substr(plus + 1));
    p.free_radius_m = num(tok[4], 'r');
    std::size_t i = 5;
    p.free_inflate = tok.size() == 8;
    if (p.free_inflate && tok[i++] != "inf") throw bad();
    p.ray_every = static_cast<std::uint32_t>(num(tok[i], 'e'));
    p.ray_scan_every = static_cast<std::uint32_t>(num(tok[i + 1], 's'));
  } else {
    throw bad();
  }
  validate(p);
  return v;
}

std::vector<std::string> default_variants() {
  return {"stitch", "stitch-1cm", "loam", "stable-pts-t3", "stable-scans-t1", "stable-scans-t2",
          "free-t2-f2-m1.0-r0.025-inf-e1-s1", "free-t2-f2-m1.0-r0.025-inf-e2-s2", "free-t2-f2-m1.0-r0.025-inf-e3-s3",
          "free-t0-f2-m1.0-r0.025-inf-e1-s1", "free-t0-f2-m1.0-r0.025-inf-e2-s2",
          "free-t2-f2-m1.0-r0.025-inf-e3-s1", "free-t2-f2-m1.0-r0.025-inf-e3-s1+sup"};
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
    } else if (a == "--fuse-only") {
      o.fuse_only = true;
    } else if (a == "--scans") {
      o.max_scans = std::stoul(value());
    } else if (a == "--near") {
      o.near_m = std::stod(value());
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
  if (pos.size() != 2) {
    throw std::runtime_error("usage: stable_map_eval BUNDLE ODOM_DIR [--poses odometry|truth] [--d M] [--near M] [--scans N] [--fuse-only] [--only A,B] [--json FILE]");
  }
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

Pose3d horizontal_mount(const config::RigConfig& rig, const std::string& what) {
  if (rig.lidars.empty()) throw std::runtime_error(what + ": no lidar");
  return rig.lidars[0].T_base_lidar;
}

// Scans in map frame, one at a time.
class ScanSource {
 public:
  explicit ScanSource(const Options& o) {
    const std::string tum = eval::complete_trajectory_path(o.odom + "/trajectory.tum");
    std::vector<eval::StampedPose> odom = eval::load_tum_trajectory(tum);
    const std::vector<eval::StampedPose> truth = eval::load_tum_trajectory(o.bundle + "/ground_truth/trajectory.tum");
    const config::RigConfig nominal =
        config::parse_rig_config(bundle::read_manifest(o.bundle + "/manifest.json").rig_yaml, o.bundle + "/manifest.json rig_yaml");
    const config::RigConfig rig = config::load_rig_config(o.bundle + "/ground_truth/extrinsics.yaml");
    if (o.truth_poses) {
      // The odometry's base in the truth's: the horizontal lidar's mounting error (header comment).
      const Pose3d base_error = horizontal_mount(rig, "extrinsics.yaml") * horizontal_mount(nominal, "rig_yaml").inverse();
      for (auto& p : odom) p.pose = pose_at(truth, p.t_s) * base_error;
    } else {
      const auto pairs = eval::associate(odom, truth);
      const eval::Alignment a = eval::align_pairs(pairs, eval::AlignMode::kSE3);
      for (auto& p : odom) p.pose = eval::apply(a, p.pose);
    }
    poses_ = std::move(odom);
    for (const auto& l : nominal.lidars) mounts_.push_back(l.T_base_lidar.translation());
    for (const auto& e : fs::directory_iterator(o.odom + "/scans")) {
      const std::string n = e.path().filename().string();
      if (n.size() == 10 && n.ends_with(".pcd")) numbers_.push_back(std::stoul(n.substr(0, 6)));
    }
    std::sort(numbers_.begin(), numbers_.end());
    if (o.max_scans > 0 && numbers_.size() > o.max_scans) numbers_.resize(o.max_scans);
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

// This thread's CPU seconds: the fusion's cost without the other processes sharing the machine's
// two cores (wall time on a loaded machine was 3-6x the CPU time).
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Why a static point was not kept, by range from its lidar: its voxel was seen by too few scans
// (the count), or enough but seen through (free space); and the output's ghosts by how many scans
// saw them.
struct Diagnosis {
  static constexpr std::array<float, 4> kRangeEdges{5.0f, 10.0f, 20.0f, 40.0f};
  std::array<std::size_t, 5> static_by_range{}, lost_count{}, lost_free{};
  std::array<std::size_t, 4> ghosts_by_scans{};  // 1-2, 3-5, 6-20, > 20 scans
  static std::size_t range_bin(float r) {
    std::size_t b = 0;
    while (b < kRangeEdges.size() && r >= kRangeEdges[b]) ++b;
    return b;
  }
  nlohmann::json to_json() const {
    return {{"range_edges_m", kRangeEdges}, {"static_by_range", static_by_range}, {"lost_count_by_range", lost_count},
            {"lost_free_by_range", lost_free}, {"ghosts_by_scans_1_2_3_5_6_20_gt20", ghosts_by_scans}};
  }
};

// What one variant keeps: the fusion's own verdict, or the voxels PCL's filter left of its output.
struct Method {
  Variant variant;
  MapFusion fusion;
  double fuse_s = 0.0, post_s = 0.0;
  std::vector<MapPoint> out;
  VoxelIndex post_kept;  // +sor: keys of the output voxels PCL kept
  bool keeps(const Eigen::Vector3f& p) const {
    if (!variant.pcl_sor) return fusion.keeps(p);
    return acceptable_point(p) &&
           post_kept.find(key_of(cell_of(p, static_cast<float>(1.0 / fusion.params().voxel_m)))) != kNoIndex;
  }
};

int run(const Options& o) {
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<std::string> names = o.only.empty() ? default_variants() : o.only;
  if (std::find(names.begin(), names.end(), "stitch-1cm") == names.end()) names.push_back("stitch-1cm");
  std::vector<Method> ms;
  for (const std::string& n : names) {
    Variant v = parse_variant(n);
    if (v.pcl_sor && !have_pcl()) throw std::runtime_error(n + ": built without PCL");
    const FusionParams p = v.params;
    ms.push_back(Method{std::move(v), MapFusion(p), 0.0, 0.0, {}, {}});
  }
  // The walk-visible surface three ways: every stitched point (1 cm grid), the points within
  // --near of their lidar, and the voxels at least two scans saw.
  FusionParams fine;
  fine.policy = Policy::kStitch;
  fine.stitch_grid_m = 0.01;
  MapFusion near_map(fine);
  FusionParams twice = parse_variant("stable-scans-t1").params;
  MapFusion twice_map(twice);
  const ScanSource source(o);
  std::vector<Eigen::Vector3f> near_points;
  for (std::size_t k = 0; k < source.size(); ++k) {
    const Scan s = source.load(k);
    for (Method& m : ms) {
      const double t0 = cpu_seconds();
      m.fusion.add_scan(s.points, s.origins);
      m.fuse_s += cpu_seconds() - t0;
    }
    twice_map.add_scan(s.points);
    near_points.clear();
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      if (static_cast<double>((s.points[i] - s.origins[i]).norm()) <= o.near_m) near_points.push_back(s.points[i]);
    }
    near_map.add_scan(near_points);
    if ((k + 1) % 100 == 0) std::fprintf(stderr, "fused %zu of %zu scans, %.0f s\n", k + 1, source.size(), seconds_since(t_start));
  }
  std::fprintf(stderr, "fused %zu scans in %.1f s\n", source.size(), seconds_since(t_start));
  if (o.fuse_only) {
    std::printf("%-36s %9s %9s %8s %8s\n", "variant", "points", "voxels", "MB", "ms/scan");
    for (const Method& m : ms) {
      std::printf("%-36s %9zu %9zu %8.1f %8.2f\n", m.variant.name.c_str(), m.fusion.output().size(), m.fusion.voxels(),
                  static_cast<double>(m.fusion.bytes()) / 1e6,
                  1e3 * m.fuse_s / static_cast<double>(std::max<std::size_t>(1, source.size())));
    }
    return 0;
  }
  for (Method& m : ms) {
    if (m.variant.params.policy == Policy::kStitch && m.variant.params.stitch_grid_m == 0.0) continue;
    m.out = m.fusion.output();
    if (!m.variant.pcl_sor) continue;
    std::vector<Eigen::Vector3f> pts;
    for (const MapPoint& p : m.out) pts.push_back(p.p);
    const double t0 = cpu_seconds();
    const std::vector<bool> inlier = pcl_statistical_inliers(pts, 50, 1.0);  // PCL's tutorial settings
    m.post_s = cpu_seconds() - t0;
    std::vector<MapPoint> kept;
    const auto inv = static_cast<float>(1.0 / m.fusion.params().voxel_m);
    for (std::size_t i = 0; i < m.out.size(); ++i) {
      if (!inlier[i]) continue;
      kept.push_back(m.out[i]);
      m.post_kept.insert(key_of(cell_of(m.out[i].p, inv)), static_cast<std::uint32_t>(kept.size() - 1));
    }
    m.out = std::move(kept);
  }
  const io::PointCloud gt = io::read_ply(o.bundle + "/ground_truth/map.ply");
  const MapLabeler labeler(gt.points, load_person_tracks(o.bundle + "/ground_truth/dynamic.jsonl"), o.d_m);
  std::vector<MapScore> scores(ms.size());
  std::vector<Diagnosis> diag(ms.size());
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
      const std::size_t bin = Diagnosis::range_bin((s.points[i] - s.origins[i]).norm());
      for (std::size_t m = 0; m < ms.size(); ++m) {
        const bool kept = ms[m].keeps(s.points[i]);
        tally_stitched(scores[m], l, kept);
        if (l != Label::kStatic) continue;
        ++diag[m].static_by_range[bin];
        if (kept) continue;
        const std::optional<MapPoint> v = ms[m].fusion.voxel_at(s.points[i]);
        const FusionParams& p = ms[m].fusion.params();
        const std::uint32_t n = !v ? 0 : p.count_unit == CountUnit::kPoints ? v->points : v->scans;
        ++(n > p.tau && p.policy == Policy::kStable ? diag[m].lost_free : diag[m].lost_count)[bin];
      }
    }
  }
  std::fprintf(stderr, "labelled in %.1f s\n", seconds_since(t_start));
  std::vector<Eigen::Vector3f> all_pts, twice_pts;
  for (const Method& m : ms) {  // stitch-1cm is always in the list (above)
    if (m.variant.name != "stitch-1cm") continue;
    for (const MapPoint& p : m.fusion.output()) {
      all_pts.push_back(p.p);
      if (twice_map.keeps(p.p)) twice_pts.push_back(p.p);
    }
  }
  std::vector<Eigen::Vector3f> near_pts;
  for (const MapPoint& p : near_map.output()) near_pts.push_back(p.p);
  // The ground-truth samples the walk saw (each definition), found once for every variant.
  const float d = labeler.d();
  std::vector<std::uint32_t> seen;        // samples within d of the stitched map
  std::vector<std::uint8_t> seen_how;     // bit 0: by a voxel two scans saw, bit 1: within --near
  {
    const PointGrid visible(all_pts, o.d_m), visible_twice(twice_pts, o.d_m), visible_near(near_pts, o.d_m);
    for (std::size_t g = 0; g < gt.points.size(); ++g) {
      if (!visible.any_within(gt.points[g], d)) continue;
      seen.push_back(static_cast<std::uint32_t>(g));
      seen_how.push_back(static_cast<std::uint8_t>((visible_twice.any_within(gt.points[g], d) ? 1 : 0) |
                                                   (visible_near.any_within(gt.points[g], d) ? 2 : 0)));
    }
  }
  struct Coverage {
    std::size_t all = 0, twice = 0, near = 0, seen = 0, seen_twice = 0, seen_near = 0;
  };
  auto cover = [&](const PointGrid* out) {
    Coverage c;
    for (std::size_t k = 0; k < seen.size(); ++k) {
      const bool hit = out == nullptr || out->any_within(gt.points[seen[k]], d);
      const bool by_twice = seen_how[k] & 1, by_near = seen_how[k] & 2;
      c.seen += 1;
      c.seen_twice += by_twice;
      c.seen_near += by_near;
      c.all += hit;
      c.twice += hit && by_twice;
      c.near += hit && by_near;
    }
    return c;
  };
  auto ratio = [](std::size_t a, std::size_t b) { return b == 0 ? 1.0 : static_cast<double>(a) / static_cast<double>(b); };
  std::fprintf(stderr, "visible surface found in %.1f s\n", seconds_since(t_start));
  nlohmann::json j;
  j["bundle"] = o.bundle;
  j["odom"] = o.odom;
  j["poses"] = o.truth_poses ? "truth" : "odometry";
  j["d_m"] = o.d_m;
  j["near_m"] = o.near_m;
  j["scans"] = source.size();
  std::printf("%-36s %9s %7s %6s %6s %7s %6s %6s %6s %8s %6s %7s %6s\n", "variant", "points", "SA%", "DA%", "AA%", "ghost%",
              "cov%", "cov2%", "covN%", "voxels", "MB", "ms/scan", "post_s");
  for (std::size_t m = 0; m < ms.size(); ++m) {
    MapScore& sc = scores[m];
    const Method& me = ms[m];
    Coverage cov;
    if (me.variant.name == "stitch") {
      sc.output_points = stitch_points;
      sc.output_static = stitch_static;
      sc.output_ghost = stitch_ghosts;
      sc.output_noise = stitch_noise;
      cov = cover(nullptr);
    } else {
      tally_output(sc, labeler, me.out);
      std::vector<Eigen::Vector3f> pts;
      pts.reserve(me.out.size());
      for (const MapPoint& p : me.out) {
        pts.push_back(p.p);
        if (labeler.label_swept(p.p) == Label::kDynamic) {
          ++diag[m].ghosts_by_scans[p.scans <= 2 ? 0 : p.scans <= 5 ? 1 : p.scans <= 20 ? 2 : 3];
        }
      }
      const PointGrid out_grid(pts, o.d_m);
      cov = cover(&out_grid);
    }
    sc.visible_surface = cov.seen;
    sc.covered_surface = cov.all;
    const double cov_twice = ratio(cov.twice, cov.seen_twice), cov_near = ratio(cov.near, cov.seen_near);
    const double ms_scan = 1e3 * me.fuse_s / static_cast<double>(std::max<std::size_t>(1, source.size()));
    const double mb = static_cast<double>(me.fusion.bytes()) / 1e6;
    std::printf("%-36s %9zu %7.3f %6.2f %6.2f %7.3f %6.2f %6.2f %6.2f %8zu %6.1f %7.2f %6.2f\n", me.variant.name.c_str(),
                sc.output_points, 100 * sc.sa(), 100 * sc.da(), 100 * sc.aa(), 100 * sc.ghost_share(), 100 * sc.coverage(),
                100 * cov_twice, 100 * cov_near, me.fusion.voxels(), mb, ms_scan, me.post_s);
    const Diagnosis& dg = diag[m];
    std::fprintf(stderr, "%-36s static by range (<5, <10, <20, <40, more m) %zu %zu %zu %zu %zu; lost to the count %zu %zu %zu %zu %zu; "
                 "to free space %zu %zu %zu %zu %zu; ghosts seen by 1-2, 3-5, 6-20, >20 scans %zu %zu %zu %zu\n",
                 me.variant.name.c_str(), dg.static_by_range[0], dg.static_by_range[1], dg.static_by_range[2], dg.static_by_range[3],
                 dg.static_by_range[4], dg.lost_count[0], dg.lost_count[1], dg.lost_count[2], dg.lost_count[3], dg.lost_count[4],
                 dg.lost_free[0], dg.lost_free[1], dg.lost_free[2], dg.lost_free[3], dg.lost_free[4], dg.ghosts_by_scans[0],
                 dg.ghosts_by_scans[1], dg.ghosts_by_scans[2], dg.ghosts_by_scans[3]);
    const FusionStats& st = me.fusion.stats();
    j["variants"].push_back({{"name", me.variant.name},
                             {"points", sc.output_points},
                             {"sa", sc.sa()},
                             {"da", sc.da()},
                             {"aa", sc.aa()},
                             {"ghost_share", sc.ghost_share()},
                             {"coverage", sc.coverage()},
                             {"coverage_seen_twice", cov_twice},
                             {"coverage_near", cov_near},
                             {"visible_surface", cov.seen},
                             {"visible_seen_twice", cov.seen_twice},
                             {"visible_near", cov.seen_near},
                             {"stitched_static", sc.stitched_static},
                             {"stitched_dynamic", sc.stitched_dynamic},
                             {"stitched_noise", sc.stitched_noise},
                             {"kept_static", sc.kept_static},
                             {"kept_dynamic", sc.kept_dynamic},
                             {"output_ghost", sc.output_ghost},
                             {"output_noise", sc.output_noise},
                             {"voxels", me.fusion.voxels()},
                             {"bytes", me.fusion.bytes()},
                             {"ms_per_scan", ms_scan},
                             {"post_filter_s", me.post_s},
                             {"rays", st.rays_cast},
                             {"ray_steps", st.ray_steps},
                             {"block_skips", st.block_skips},
                             {"diagnosis", dg.to_json()}});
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
