// read_kitti_bin on files written here (both layouts, sizes that fit neither, hostile values) and
// kitti_scan_from_cloud on a synthetic scan in KITTI's point order (lasers top-down, each sweeping
// azimuth from the front round to the front).
#include "armap/io/kitti_bin.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "armap/io/io_error.hpp"
#include "armap/io/kitti_rings.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::io {
namespace {

std::vector<std::uint8_t> floats_le(const std::vector<float>& v) {
  std::vector<std::uint8_t> out(v.size() * 4);
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &v[i], 4);
    for (int b = 0; b < 4; ++b) out[i * 4 + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(bits >> (8 * b));
  }
  return out;
}

TEST(KittiBin, ReadsXyzAndXyzIntensity) {
  test::ScratchDir dir("kitti-bin");
  const std::string xyz = dir.path("xyz.bin"), xyzi = dir.path("xyzi.bin");
  // 5 points: 60 bytes, a multiple of 12 only; 5 points with reflectance: 80 bytes, of 16 only.
  std::vector<float> a, b;
  for (int i = 0; i < 5; ++i) {
    const float x = 1.5f + static_cast<float>(i), y = -2.0f * static_cast<float>(i), z = 0.25f;
    a.insert(a.end(), {x, y, z});
    b.insert(b.end(), {x, y, z, 0.1f * static_cast<float>(i)});
  }
  test::write_file(xyz, floats_le(a));
  test::write_file(xyzi, floats_le(b));
  const PointCloud ca = read_kitti_bin(xyz);
  ASSERT_EQ(ca.size(), 5u);
  EXPECT_TRUE(ca.intensity.empty());
  EXPECT_EQ(ca.points[3], Eigen::Vector3f(4.5f, -6.0f, 0.25f));
  const PointCloud cb = read_kitti_bin(xyzi);
  ASSERT_EQ(cb.size(), 5u);
  ASSERT_EQ(cb.intensity.size(), 5u);
  EXPECT_EQ(cb.intensity[2], 0.2f);
  EXPECT_EQ(cb.points[3], ca.points[3]);
  // Asked for explicitly, the other layout does not fit.
  EXPECT_THROW(read_kitti_bin(xyz, KittiBinLayout::kXyzIntensity), IoError);
  EXPECT_THROW(read_kitti_bin(xyzi, KittiBinLayout::kXyz), IoError);
}

TEST(KittiBin, ResolvesSizesThatFitBothLayoutsByTheReflectanceRange) {
  test::ScratchDir dir("kitti-bin");
  // 4 xyz points = 48 bytes = 3 xyzi points: the 4th, 8th, 12th floats decide.
  std::vector<float> xyz = {10, 20, 1, 11, 21, 1, 12, 22, 1, 13, 23, 1};
  test::write_file(dir.path("a.bin"), floats_le(xyz));
  EXPECT_EQ(read_kitti_bin(dir.path("a.bin")).size(), 4u);
  std::vector<float> xyzi = {10, 20, 1, 0.5f, 11, 21, 1, 0.0f, 12, 22, 1, 1.0f};
  test::write_file(dir.path("b.bin"), floats_le(xyzi));
  const PointCloud c = read_kitti_bin(dir.path("b.bin"));
  EXPECT_EQ(c.size(), 3u);
  EXPECT_EQ(c.intensity.size(), 3u);
  EXPECT_EQ(read_kitti_bin(dir.path("b.bin"), KittiBinLayout::kXyz).size(), 4u);
}

TEST(KittiBin, RefusesSizesOfNeitherLayoutNonFiniteValuesAndMissingFiles) {
  test::ScratchDir dir("kitti-bin");
  test::write_file(dir.path("odd.bin"), std::vector<std::uint8_t>(50, 0));
  try {
    read_kitti_bin(dir.path("odd.bin"));
    FAIL() << "expected an IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("50 bytes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_kitti_bin(dir.path("odd.bin"), KittiBinLayout::kXyz), IoError);
  test::write_file(dir.path("nan.bin"), floats_le({1, 2, 3, std::numeric_limits<float>::quiet_NaN(), 1, 1}));
  try {
    read_kitti_bin(dir.path("nan.bin"), KittiBinLayout::kXyz);
    FAIL() << "expected an IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_kitti_bin(dir.path("missing.bin")), IoError);
  test::write_file(dir.path("empty.bin"), {});
  EXPECT_EQ(read_kitti_bin(dir.path("empty.bin")).size(), 0u);
}

// Four lasers, top first, each sweeping 0 -> 2 pi in 1000 steps with a run of missing returns
// (40 deg) and the last 30 deg missing on one laser, with 0.05 rad of backward jitter now and then.
PointCloud synthetic_kitti(int lasers) {
  PointCloud c;
  for (int l = 0; l < lasers; ++l) {
    const double el = (2.0 - 0.4 * l) * std::numbers::pi / 180.0;
    for (int k = 0; k < 1000; ++k) {
      double az = 2.0 * std::numbers::pi * (k + 0.5) / 1000.0;
      if (az > 1.0 && az < 1.7) continue;
      if (l == 2 && az > 2.0 * std::numbers::pi - 0.5) continue;
      if (k % 97 == 0) az -= 0.05;
      const double r = 5.0 + 0.01 * k;
      c.points.emplace_back(static_cast<float>(r * std::cos(el) * std::cos(az)),
                            static_cast<float>(r * std::cos(el) * std::sin(az)), static_cast<float>(r * std::sin(el)));
    }
  }
  return c;
}

TEST(KittiRings, RecoversLasersFromAzimuthWraps) {
  const PointCloud c = synthetic_kitti(4);
  KittiRingStats stats;
  const Scan scan = kitti_scan_from_cloud(c, 1234, &stats);
  EXPECT_EQ(stats.rings, 4);
  ASSERT_EQ(scan.points.size(), c.size());
  EXPECT_EQ(scan.stamp_tst_us, 1234);
  EXPECT_EQ(scan.frame, ScanFrame::kLidar);
  // Ring 0 = lowest beam = the last laser in the file; elevation rises with the ring.
  std::vector<double> el_sum(4, 0), n(4, 0);
  for (const LidarPoint& p : scan.points) {
    ASSERT_LT(p.ring, 4);
    el_sum[p.ring] +=
        std::atan2(static_cast<double>(p.z), std::hypot(static_cast<double>(p.x), static_cast<double>(p.y)));
    n[p.ring] += 1;
    EXPECT_GE(p.dt_ns, 0);
    EXPECT_LE(p.dt_ns, 100'000'000);
  }
  for (int r = 1; r < 4; ++r) EXPECT_GT(el_sum[r] / n[r], el_sum[r - 1] / n[r - 1]);
  EXPECT_EQ(scan.points.front().ring, 3);
  EXPECT_EQ(scan.points.back().ring, 0);
  // dt_ns is the azimuth fraction of 100 ms: a point at azimuth pi is fired at 50 ms.
  const LidarPoint& half = scan.points[500];
  const double a = std::atan2(static_cast<double>(half.y), static_cast<double>(half.x));
  const double az = a < 0 ? a + 2 * std::numbers::pi : a;
  EXPECT_NEAR(half.dt_ns, az / (2 * std::numbers::pi) * 1e8, 1.0);
}

TEST(KittiRings, RefusesMoreRingsThanTheExtractorHolds) {
  PointCloud c;
  // 200 sweeps of 10 returns each, azimuth 0.1 .. 6.1 rad.
  for (int i = 0; i < 200; ++i) {
    for (int k = 0; k < 10; ++k) {
      const float az = 0.1f + 0.6f * static_cast<float>(k);
      c.points.emplace_back(std::cos(az), std::sin(az), 0.0f);
    }
  }
  EXPECT_THROW(kitti_scan_from_cloud(c), std::invalid_argument);
  EXPECT_EQ(kitti_scan_from_cloud(PointCloud{}).points.size(), 0u);
  // A non-finite point does not disturb the ring count.
  PointCloud d = synthetic_kitti(2);
  d.points[10] = Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f);
  KittiRingStats s;
  kitti_scan_from_cloud(d, 0, &s);
  EXPECT_EQ(s.rings, 2);
}

}  // namespace
}  // namespace armap::io
