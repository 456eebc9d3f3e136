// A static room scanned by a walking lidar while one person walks past and another stands still
// for 3 s and then walks away; points ray-cast here, analytically. The stable map must drop the
// people and keep the walls; the count threshold alone keeps the standing person.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "armap/stable_map/map_eval.hpp"
#include "armap/stable_map/map_fusion.hpp"

namespace armap::stable_map {
namespace {

using V = Eigen::Vector3f;
using D = Eigen::Vector3d;

constexpr double kRoomX = 10.0, kRoomY = 6.0, kRoomZ = 3.0;
constexpr double kSensorZ = 1.2;
constexpr double kScanS = 0.1;
constexpr int kScans = 60;

struct Person {
  double radius, height;
  D at(double t) const { return position(t); }
  D (*position)(double);
};

D walker(double t) { return {1.0 + 1.3 * t, 4.5, 0.0}; }                              // walks past
D stander(double t) { return {t < 3.0 ? 8.5 : 8.5 - 1.0 * (t - 3.0), 1.0, 0.0}; }  // stands 3 s, leaves
// The operator's gait as the simulator's (docs/simulator.md): 2 cm bob, ~1 deg of pitch and roll at
// the step frequency, so the rings sweep over the surfaces from scan to scan.
D sensor(double t) { return {2.0 + 1.0 * t, 2.0, kSensorZ + 0.02 * std::sin(2 * std::numbers::pi * 1.8 * t)}; }
double pitch(double t) { return 0.012 * std::sin(2 * std::numbers::pi * 1.8 * t + 0.5); }
double roll(double t) { return 0.017 * std::sin(2 * std::numbers::pi * 0.9 * t); }

// Distance along o + s d to the inside of the room's box.
double room_hit(const D& o, const D& d) {
  double s = 1e9;
  const D hi(kRoomX, kRoomY, kRoomZ);
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 1e-12) s = std::min(s, (hi[a] - o[a]) / d[a]);
    if (d[a] < -1e-12) s = std::min(s, -o[a] / d[a]);
  }
  return s;
}

std::optional<double> cylinder_hit(const D& o, const D& d, const D& base, double r, double h) {
  const Eigen::Vector2d oc = o.head<2>() - base.head<2>(), dd = d.head<2>();
  const double a = dd.squaredNorm(), b = 2 * oc.dot(dd), c = oc.squaredNorm() - r * r;
  const double disc = b * b - 4 * a * c;
  if (a < 1e-12 || disc < 0) return std::nullopt;
  const double s = (-b - std::sqrt(disc)) / (2 * a);
  if (s <= 0) return std::nullopt;
  const double z = o.z() + s * d.z();
  if (z < base.z() || z > base.z() + h) return std::nullopt;
  return s;
}

struct Scene {
  std::vector<std::vector<V>> scans, origins;
  std::vector<std::vector<double>> times;
  std::vector<PersonTrack> tracks;
  std::vector<V> surface;
};

Scene make_scene() {
  Scene sc;
  const std::vector<Person> people{{0.25, 1.75, walker}, {0.24, 1.8, stander}};
  std::uint64_t state = 12345;
  auto noise = [&] {  // uniform +-1.5 cm, splitmix64: the same numbers everywhere
    state += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return 0.03 * (static_cast<double>(z >> 11) / 9007199254740992.0 - 0.5);
  };
  for (int k = 0; k < kScans; ++k) {
    std::vector<V> pts, org;
    std::vector<double> ts;
    for (int az = 0; az < 900; ++az) {
      const double t = k * kScanS + kScanS * az / 900.0;
      const D o = sensor(t);
      const double yaw = 2 * std::numbers::pi * az / 900.0;
      for (int ring = 0; ring < 16; ++ring) {
        const double el = (-15.0 + 2.0 * ring) * std::numbers::pi / 180.0 + pitch(t) * std::cos(yaw) +
                          roll(t) * std::sin(yaw);
        const D d(std::cos(el) * std::cos(yaw), std::cos(el) * std::sin(yaw), std::sin(el));
        double s = room_hit(o, d);
        for (const Person& p : people) {
          if (auto h = cylinder_hit(o, d, p.at(t), p.radius, p.height)) s = std::min(s, *h);
        }
        s += noise();
        pts.push_back((o + s * d).cast<float>());
        org.push_back(o.cast<float>());
        ts.push_back(t);
      }
    }
    sc.scans.push_back(std::move(pts));
    sc.origins.push_back(std::move(org));
    sc.times.push_back(std::move(ts));
  }
  for (const Person& p : people) {
    PersonTrack tr;
    tr.radius_m = p.radius;
    tr.height_m = p.height;
    for (int i = 0; i <= kScans; ++i) {  // 10 Hz, as dynamic.jsonl
      const double t = 0.1 * i;
      tr.t_s.push_back(t);
      tr.base.push_back(p.at(t));
    }
    sc.tracks.push_back(tr);
  }
  constexpr double kS = 0.02;
  for (double u = 0; u <= kRoomX; u += kS) {
    for (double v = 0; v <= kRoomY; v += kS) {
      sc.surface.emplace_back(u, v, 0.0);
      sc.surface.emplace_back(u, v, kRoomZ);
    }
    for (double z = 0; z <= kRoomZ; z += kS) {
      sc.surface.emplace_back(u, 0.0, z);
      sc.surface.emplace_back(u, kRoomY, z);
    }
  }
  for (double v = 0; v <= kRoomY; v += kS) {
    for (double z = 0; z <= kRoomZ; z += kS) {
      sc.surface.emplace_back(0.0, v, z);
      sc.surface.emplace_back(kRoomX, v, z);
    }
  }
  return sc;
}

const Scene& scene() {
  static const Scene s = make_scene();
  return s;
}

MapScore score(const FusionParams& params) {
  const Scene& sc = scene();
  MapFusion map(params);
  for (int k = 0; k < kScans; ++k) map.add_scan(sc.scans[k], sc.origins[k]);
  const MapLabeler labeler(sc.surface, sc.tracks, 0.05);
  MapScore s;
  for (int k = 0; k < kScans; ++k) {
    for (std::size_t i = 0; i < sc.scans[k].size(); ++i) {
      tally_stitched(s, labeler.label_at(sc.scans[k][i], sc.times[k][i]), map.keeps(sc.scans[k][i]));
    }
  }
  const auto out = map.output();
  tally_output(s, labeler, out);
  std::vector<V> pts, all;
  for (const auto& m : out) pts.push_back(m.p);
  for (const auto& scan : sc.scans) all.insert(all.end(), scan.begin(), scan.end());
  tally_coverage(s, sc.surface, PointGrid(all, 0.05), PointGrid(pts, 0.05), 0.05f);
  std::printf("%s: SA %.4f DA %.4f ghost %.5f coverage %.4f (%zu points)\n", policy_name(params.policy), s.sa(), s.da(),
              s.ghost_share(), s.coverage(), s.output_points);
  return s;
}

TEST(StableMapRoom, TheSceneHasPeopleInIt) {
  FusionParams p;
  p.policy = Policy::kLoam;
  const MapScore s = score(p);
  EXPECT_GT(s.stitched_dynamic, 5000u);
  EXPECT_GT(s.output_ghost, 0.01 * static_cast<double>(s.output_points));
  EXPECT_EQ(s.kept_static, s.stitched_static);  // LOAM keeps everything
  EXPECT_LT(s.stitched_noise, 0.001 * static_cast<double>(s.stitched_static));
}

// The room's floor far from the walk is seen by one scan per voxel (16 rings, 6 s): tau = 2 scans
// alone drops those, ~5 % of the static points (SA 0.9458); the surface support keeps them.
TEST(StableMapRoom, FreeSpaceEvidenceRemovesBothPeopleAndKeepsTheWalls) {
  FusionParams p;
  p.free_space = true;
  const MapScore s = score(p);  // measured: SA 0.9918, DA 0.9411, ghost 0.0036, coverage 0.9580
  EXPECT_LT(s.ghost_share(), 0.005);
  EXPECT_GE(s.da(), 0.93);
  EXPECT_GE(s.sa(), 0.94);
  EXPECT_GE(s.coverage(), 0.65);
}

TEST(StableMapRoom, TheCountThresholdAloneKeepsThePersonWhoStoodStill) {
  FusionParams p;
  p.free_space = false;
  const MapScore s = score(p);  // measured: SA 0.9918, DA 0.7136, ghost 0.0156
  EXPECT_GE(s.sa(), 0.94);
  EXPECT_GT(s.ghost_share(), 0.01);
  EXPECT_LT(s.da(), 0.8);
}

TEST(StableMapRoom, TheSameScansGiveTheSameMap) {
  const Scene& sc = scene();
  auto run = [&] {
    FusionParams p;
    p.free_space = true;
    MapFusion map(p);
    for (int k = 0; k < kScans; ++k) map.add_scan(sc.scans[k], sc.origins[k]);
    return map.output();
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].p, b[i].p);
}

// Partitions (one MapFusion per thread, each owning alternate x slabs) merge into exactly the map
// one instance makes: every voxel, its centroid, counts, view and order; with surface support too,
// whose neighbourhoods cross the slab borders.
TEST(StableMapRoom, PartitionsMergeIntoTheOneInstanceMap) {
  const Scene& sc = scene();
  for (std::uint32_t support : {0u, 2u}) {
    SCOPED_TRACE("support_radius_voxels " + std::to_string(support));
    FusionParams p;
    p.free_space = true;
    p.partition_slab_voxels = 16;  // 0.8 m: a dozen slab borders across the room
    p.support_radius_voxels = support;
    MapFusion one(p);
    for (int k = 0; k < kScans; ++k) one.add_scan(sc.scans[k], sc.origins[k]);
    const auto expected = one.output();
    for (std::uint32_t parts : {2u, 3u}) {
      std::vector<std::vector<MapPoint>> outputs;
      std::vector<Eigen::Vector3f> walk;
      for (std::uint32_t i = 0; i < parts; ++i) {
        FusionParams q = p;
        q.partitions = parts;
        q.partition = i;
        MapFusion part(q);
        for (int k = 0; k < kScans; ++k) part.add_scan(sc.scans[k], sc.origins[k]);
        outputs.push_back(part.output());
        EXPECT_LT(outputs.back().size(), expected.size());
        walk.assign(part.walk().begin(), part.walk().end());  // every partition saw every sweep
      }
      const auto merged = merge_partitions(outputs, p, walk);
      ASSERT_EQ(merged.size(), expected.size()) << parts << " partitions";
      for (std::size_t i = 0; i < merged.size(); ++i) {
        ASSERT_EQ(merged[i].p, expected[i].p) << i;
        ASSERT_EQ(merged[i].points, expected[i].points) << i;
        ASSERT_EQ(merged[i].scans, expected[i].scans) << i;
        ASSERT_EQ(merged[i].view, expected[i].view) << i;
        ASSERT_EQ(merged[i].first_seen, expected[i].first_seen) << i;
      }
    }
    FusionParams bad = p;
    bad.partitions = 2;
    bad.partition = 2;
    EXPECT_THROW(MapFusion{bad}, std::invalid_argument);
  }
}

}  // namespace
}  // namespace armap::stable_map
