// SubmapBuilder and find_loop_candidates on a made-up walk: sweeps of a few points each, so every
// figure can be checked by hand.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "armap/submap/loop_candidates.hpp"
#include "armap/submap/submap_builder.hpp"

namespace armap::submap {
namespace {

constexpr TstUs kT0 = 1'780'000'000'000'000;

// A sweep with one point 2 m ahead of the base and one 1 m to its left, 1 m up.
Scan two_points() {
  Scan s;
  s.frame = ScanFrame::kBase;
  LidarPoint a, b;
  a.x = 2.0f;
  b.y = 1.0f;
  b.z = 1.0f;
  s.points = {a, b};
  return s;
}

// Walks along x at `speed` m/s for `seconds` at 10 Hz, then (if back) the same way back.
std::vector<Submap> walk(SubmapBuilder& builder, double speed, double seconds, bool back) {
  std::vector<Submap> out;
  const Scan scan = two_points();
  std::size_t k = 0;
  const int n = static_cast<int>(seconds * 10);
  for (int leg = 0; leg < (back ? 2 : 1); ++leg) {
    for (int i = 0; i < n; ++i, ++k) {
      const double x = leg == 0 ? speed * i * 0.1 : speed * (n - i) * 0.1;
      const double yaw = leg == 0 ? 0.0 : std::numbers::pi;
      const Pose3d T = Pose3d::from_xyz_rpy({x, 0, 0}, 0, 0, yaw);
      if (auto s = builder.add_scan(k, kT0 + static_cast<TstUs>(k) * 100'000, T, scan)) out.push_back(std::move(*s));
    }
  }
  if (auto s = builder.finish()) out.push_back(std::move(*s));
  return out;
}

TEST(SubmapBuilder, CutsByDistanceAndPosesEachSubmapAtItsMiddleSweep) {
  SubmapBuilder builder;  // 3 m
  const std::vector<Submap> submaps = walk(builder, 1.0, 12.0, false);
  // 12 m at 1 m/s: a submap closes when a sweep is 3 m past its first, which starts the next.
  ASSERT_EQ(submaps.size(), 4U);
  std::size_t total = 0;
  for (std::size_t i = 0; i < submaps.size(); ++i) {
    const Submap& s = submaps[i];
    EXPECT_EQ(s.index, i);
    total += s.scans.size();
    ASSERT_EQ(s.T_submap_scan.size(), s.scans.size());
    // The submap's pose is its middle sweep's, and that sweep sits at the identity in it.
    EXPECT_LT(s.T_submap_scan[s.middle].translation().norm(), 1e-12);
    EXPECT_NEAR(s.T_map_submap.translation().x(), 0.1 * static_cast<double>(s.scans[s.middle]), 1e-9);
    EXPECT_NEAR(s.path_m, 0.1 * static_cast<double>(s.scans[s.middle]), 1e-9);
    EXPECT_EQ(s.stamp_tst_us, kT0 + static_cast<TstUs>(s.scans[s.middle]) * 100'000);
  }
  EXPECT_EQ(total, 120U);  // every sweep in exactly one submap
  EXPECT_EQ(submaps[0].scans.size(), 30U);
}

TEST(SubmapBuilder, PointsAreInTheSubmapFrame) {
  SubmapParams p;
  p.voxel_m = 0.01;  // fine enough that the two points of each sweep keep voxels of their own
  SubmapBuilder builder(p);
  const std::vector<Submap> submaps = walk(builder, 1.0, 3.0, false);
  ASSERT_FALSE(submaps.empty());
  const Submap& s = submaps.front();
  // Every point, moved back into the map, is one of the sweeps' points: (x + 2, 0, 0) or (x, 1, 1).
  for (const Eigen::Vector3f& q : s.points) {
    const Eigen::Vector3d m = s.T_map_submap * q.cast<double>();
    const bool ahead = std::abs(m.y()) < 1e-4 && std::abs(m.z()) < 1e-4;
    const bool left = std::abs(m.y() - 1.0) < 1e-4 && std::abs(m.z() - 1.0) < 1e-4;
    EXPECT_TRUE(ahead || left) << m.transpose();
  }
  EXPECT_GE(s.points.size(), 2U * 10U);
}

TEST(SubmapBuilder, StandingStillClosesByTime) {
  SubmapBuilder builder;  // 5 s
  const std::vector<Submap> submaps = walk(builder, 0.0, 20.0, false);
  ASSERT_EQ(submaps.size(), 4U);
  for (const Submap& s : submaps) EXPECT_EQ(s.scans.size(), 50U);
  // All the points of a place seen 50 times collapse onto its two voxels.
  EXPECT_EQ(submaps[0].points.size(), 2U);
}

TEST(SubmapBuilder, ACornerClosesTheSubmap) {
  SubmapBuilder builder;
  const Scan scan = two_points();
  std::vector<Submap> out;
  for (int k = 0; k < 20; ++k) {  // turning on the spot at 1 rad/s
    const Pose3d T = Pose3d::from_xyz_rpy({0, 0, 0}, 0, 0, 0.1 * k);
    if (auto s = builder.add_scan(static_cast<std::size_t>(k), kT0 + k * 100'000, T, scan)) out.push_back(*s);
  }
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].scans.size(), 16U);  // sweep 16 is 1.6 rad from sweep 0 (>= pi/2)
}

TEST(LoopCandidates, ARevisitIsACandidateAndTheWalkItselfIsNot) {
  SubmapBuilder builder;
  const std::vector<Submap> submaps = walk(builder, 1.0, 40.0, true);  // 40 m out, 40 m back
  const std::vector<LoopCandidate> c = find_loop_candidates(submaps);
  ASSERT_FALSE(c.empty());
  for (const LoopCandidate& l : c) {
    const Submap& a = submaps[l.newer];
    const Submap& b = submaps[l.older];
    EXPECT_LE(l.distance_m, 5.0);
    EXPECT_GE(tst_to_seconds(a.stamp_tst_us - b.stamp_tst_us), 30.0);
    EXPECT_GE(a.path_m - b.path_m, 10.0);
  }
  // The way back passes every place of the way out more than 15 m from the turn.
  std::size_t older_matched = 0;
  for (const Submap& s : submaps) {
    if (s.path_m > 40.0 || s.T_map_submap.translation().x() > 25.0) continue;
    bool found = false;
    for (const LoopCandidate& l : c) found = found || l.older == s.index;
    older_matched += found ? 1 : 0;
    EXPECT_TRUE(found) << "submap " << s.index << " at x " << s.T_map_submap.translation().x();
  }
  EXPECT_GT(older_matched, 5U);
}

// armap-map verifies each submap's candidates as it closes: submap by submap they must be
// find_loop_candidates' pairs, in its order.
TEST(LoopCandidates, EachSubmapsCandidatesAreTheWholeWalksInOrder) {
  SubmapBuilder builder;
  const std::vector<Submap> submaps = walk(builder, 1.0, 40.0, true);
  const std::vector<LoopCandidate> all = find_loop_candidates(submaps);
  std::vector<LoopCandidate> incremental;
  for (std::size_t i = 0; i < submaps.size(); ++i) {
    // Only the submaps closed so far, as the walk has them.
    const std::span<const Submap> so_far(submaps.data(), i + 1);
    for (const LoopCandidate& c : loop_candidates_of(so_far, i)) incremental.push_back(c);
  }
  ASSERT_EQ(incremental.size(), all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    EXPECT_EQ(incremental[k].newer, all[k].newer);
    EXPECT_EQ(incremental[k].older, all[k].older);
    EXPECT_EQ(incremental[k].distance_m, all[k].distance_m);
  }
  EXPECT_THROW(loop_candidates_of(submaps, submaps.size()), std::invalid_argument);
}

TEST(LoopCandidates, StandingStillForMinutesIsNoLoop) {
  SubmapBuilder builder;
  const std::vector<Submap> submaps = walk(builder, 0.0, 120.0, false);
  EXPECT_TRUE(find_loop_candidates(submaps).empty());
}

TEST(SubmapBuilder, KeepsEachLidarsPointsApartWithTheSweepTheyCameFrom) {
  SubmapParams p;
  p.max_length_m = 100.0;
  p.max_duration_s = 100.0;
  SubmapBuilder builder(p);
  // Four sweeps standing still: lidar 0 sees (2, 0, 0) in every one, lidar 1 the same place in
  // sweeps 2 and 3 only and (0, 1, 1) in sweep 3 only.
  for (std::size_t k = 0; k < 4; ++k) {
    Scan s;
    s.frame = ScanFrame::kBase;
    LidarPoint a;
    a.x = 2.0f;
    s.points.push_back(a);
    if (k >= 2) {
      LidarPoint b = a;
      b.lidar_id = 1;
      s.points.push_back(b);
    }
    if (k == 3) {
      LidarPoint c;
      c.y = 1.0f;
      c.z = 1.0f;
      c.lidar_id = 1;
      s.points.push_back(c);
    }
    EXPECT_FALSE(builder.add_scan(k, kT0 + static_cast<TstUs>(k) * 100'000, Pose3d{}, s));
  }
  const auto submap = builder.finish();
  ASSERT_TRUE(submap);
  ASSERT_EQ(submap->points.size(), 3U);
  ASSERT_EQ(submap->point_scan.size(), 3U);
  ASSERT_EQ(submap->lidars.size(), 2U);
  EXPECT_EQ(submap->lidars[0].lidar_id, 0);
  EXPECT_EQ(submap->lidars[0].begin, 0U);
  EXPECT_EQ(submap->lidars[0].end, 1U);
  EXPECT_EQ(submap->lidars[1].lidar_id, 1);
  EXPECT_EQ(submap->lidars[1].begin, 1U);
  EXPECT_EQ(submap->lidars[1].end, 3U);
  // Lidar 0's point: sweeps 0..3, mean position 1.5.
  EXPECT_NEAR(submap->points[0].x(), 2.0f, 1e-5f);
  EXPECT_NEAR(submap->point_scan[0], 1.5f, 1e-5f);
  // Lidar 1's: the shared place from sweeps 2 and 3 (2.5), the other from sweep 3 alone.
  for (std::size_t i = 1; i < 3; ++i) {
    const bool shared = submap->points[i].x() > 1.0f;
    EXPECT_NEAR(submap->point_scan[i], shared ? 2.5f : 3.0f, 1e-5f);
  }
}

TEST(Submaps, InvalidParametersThrow) {
  SubmapParams p;
  p.max_length_m = 0;
  EXPECT_THROW(SubmapBuilder{p}, std::invalid_argument);
  p = {};
  p.voxel_m = 0;
  EXPECT_THROW(SubmapBuilder{p}, std::invalid_argument);
  LoopCandidateParams l;
  l.max_distance_m = -1;
  EXPECT_THROW(find_loop_candidates({}, l), std::invalid_argument);
}

}  // namespace
}  // namespace armap::submap
