// The scan spool: sweeps come back as written, and a damaged or cut file reads back to its last
// complete sweep with the damage named, never past it.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "armap/io/io_error.hpp"
#include "armap/io/scan_spool.hpp"
#include "io_test_util.hpp"

namespace armap::io {
namespace {

Scan sample_scan(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-40.f, 40.f);
  Scan s;
  s.stamp_tst_us = 1'778'578'000'000'000 + seed;
  s.lidar_id = 0xFF;
  s.frame = ScanFrame::kBase;
  for (std::size_t i = 0; i < n; ++i) {
    LidarPoint p;
    p.x = u(rng);
    p.y = u(rng);
    p.z = u(rng);
    p.dt_ns = static_cast<std::int32_t>(rng() % 200'000'000) - 100'000'000;
    p.intensity = static_cast<float>(rng() % 256);
    p.ring = static_cast<std::uint16_t>(rng() % 16);
    p.lidar_id = static_cast<std::uint8_t>(rng() % 2);
    p.return_index = static_cast<std::uint8_t>(rng() % 2);
    s.points.push_back(p);
  }
  return s;
}

void expect_same(const Scan& a, const Scan& b) {
  EXPECT_EQ(a.stamp_tst_us, b.stamp_tst_us);
  EXPECT_EQ(a.lidar_id, b.lidar_id);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const LidarPoint &p = a.points[i], &q = b.points[i];
    ASSERT_EQ(p.x, q.x);
    ASSERT_EQ(p.y, q.y);
    ASSERT_EQ(p.z, q.z);
    ASSERT_EQ(p.dt_ns, q.dt_ns);
    ASSERT_EQ(p.intensity, q.intensity);
    ASSERT_EQ(p.ring, q.ring);
    ASSERT_EQ(p.lidar_id, q.lidar_id);
    ASSERT_EQ(p.return_index, q.return_index);
  }
}

TEST(ScanSpool, SweepsComeBackAsWritten) {
  test::TempDir dir;
  const std::string path = dir.path("s.spool");
  ScanSpoolWriter w(path);
  std::vector<Scan> in;
  for (std::uint32_t k = 0; k < 12; ++k) {
    in.push_back(sample_scan(k == 3 ? 0 : 5000 + 97 * k, k));  // an empty sweep too
    w.append(100 + k, in.back());
  }
  w.close();
  EXPECT_EQ(w.sweeps(), 12U);
  EXPECT_EQ(w.bytes(), std::filesystem::file_size(path));
  ScanSpoolReader r(path);
  std::uint64_t index = 0;
  Scan s;
  for (std::uint32_t k = 0; k < 12; ++k) {
    ASSERT_TRUE(r.next(index, s)) << r.damage();
    EXPECT_EQ(index, 100 + k);
    expect_same(s, in[k]);
    EXPECT_EQ(s.frame, ScanFrame::kBase);
  }
  EXPECT_FALSE(r.next(index, s));
  EXPECT_EQ(r.damage(), "");
}

TEST(ScanSpool, IntensityIsStoredAsAByte) {
  test::TempDir dir;
  Scan s = sample_scan(3, 1);
  s.points[0].intensity = 300.f;
  s.points[1].intensity = -2.f;
  s.points[2].intensity = 17.4f;
  ScanSpoolWriter w(dir.path("s.spool"));
  w.append(0, s);
  w.close();
  ScanSpoolReader r(dir.path("s.spool"));
  std::uint64_t index;
  Scan got;
  ASSERT_TRUE(r.next(index, got));
  EXPECT_EQ(got.points[0].intensity, 255.f);
  EXPECT_EQ(got.points[1].intensity, 0.f);
  EXPECT_EQ(got.points[2].intensity, 17.f);
}

TEST(ScanSpoolHostile, CutFileReadsToItsLastCompleteSweep) {
  test::TempDir dir;
  const std::string path = dir.path("s.spool");
  ScanSpoolWriter w(path);
  for (std::uint32_t k = 0; k < 3; ++k) w.append(k, sample_scan(1000, k));
  w.close();
  const std::vector<std::uint8_t> whole = test::read_file(path);
  const std::size_t record = 28 + 1000 * 20;
  for (std::size_t cut : {whole.size() - 1, whole.size() - 20, whole.size() - record + 5, std::size_t{12} + 3}) {
    std::vector<std::uint8_t> part(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(cut));
    test::write_file(path, part);
    ScanSpoolReader r(path);
    std::uint64_t index;
    Scan s;
    std::size_t got = 0;
    while (r.next(index, s)) ++got;
    EXPECT_EQ(got, (cut - 12) / record) << cut;
    EXPECT_NE(r.damage().find("sweep record at byte " + std::to_string(12 + got * record)), std::string::npos)
        << r.damage();
  }
}

TEST(ScanSpoolHostile, BadMagicAndRandomBytes) {
  test::TempDir dir;
  const std::string path = dir.path("s.spool");
  test::write_text(path, "not a spool at all");
  EXPECT_THROW(ScanSpoolReader{path}, IoError);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<std::uint8_t> b = {'A', 'R', 'M', 'S', 'P', 'O', 'O', 'L', 1, 0, 0, 0};
    const auto body = test::random_bytes(rng, rng() % 4000);
    b.insert(b.end(), body.begin(), body.end());
    if (trial % 2 == 0 && b.size() >= 16) b[12] = 'S', b[13] = 'W', b[14] = 'E', b[15] = 'P';
    test::write_file(path, b);
    ScanSpoolReader r(path);
    std::uint64_t index;
    Scan s;
    int n = 0;
    while (r.next(index, s)) ASSERT_LT(++n, 1000);
    EXPECT_TRUE(body.empty() || !r.damage().empty() || n > 0);
  }
}

}  // namespace
}  // namespace armap::io
