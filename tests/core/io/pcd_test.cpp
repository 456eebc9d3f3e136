#include <gtest/gtest.h>
#include <lzf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "armap/io/byte_order.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/pcd.hpp"
#include "io_test_util.hpp"

namespace armap::io {
namespace {

using Bytes = std::vector<std::uint8_t>;

using test::expect_equal;
using test::sample_cloud;
using test::with_header;

std::string error_of(const std::string& path) { return test::io_error_of(read_pcd, path); }

std::string xyz_header(const std::string& data, std::uint64_t points) {
  return "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + std::to_string(points) +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

TEST(Pcd, RoundTripBinaryAsciiAndCompressed) {
  test::TempDir dir;
  for (auto format : {PcdFormat::kBinary, PcdFormat::kAscii, PcdFormat::kBinaryCompressed}) {
    for (bool all : {false, true}) {
      const PointCloud in = sample_cloud(2000, all);
      const std::string path = dir.path("c.pcd");
      write_pcd(path, in, format);
      expect_equal(read_pcd(path), in);
    }
  }
}

TEST(Pcd, WrittenHeaderAndLayout) {
  test::TempDir dir;
  const std::string path = dir.path("c.pcd");
  PointCloud c;
  c.points = {{1.f, 2.f, 3.f}};
  c.normals = {{0.f, 0.f, 1.f}};
  c.intensity = {9.f};
  c.ring = {3};
  c.time_s = {0.25};
  c.stamp_tst_us = 1'778'578'000'000'001;
  write_pcd(path, c);
  // t is float32 and last: PCL's pcl_voxel_grid crashed on the former 8-byte t in that place.
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\n"
      "# armap stamp_tst_us 1778578000000001 (2026-05-12T09:26:40.000001Z; t = float32 seconds from it)\n"
      "VERSION 0.7\n"
      "FIELDS x y z normal_x normal_y normal_z intensity ring t\n"
      "SIZE 4 4 4 4 4 4 4 2 4\nTYPE F F F F F F F U F\nCOUNT 1 1 1 1 1 1 1 1 1\n"
      "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA binary\n";
  const Bytes b = test::read_file(path);
  ASSERT_EQ(b.size(), header.size() + 7 * 4 + 2 + 4);
  EXPECT_EQ(std::string(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(header.size())), header);
  const std::uint8_t* d = b.data() + header.size();
  EXPECT_EQ(load_le_f32(d + 20), 1.f);  // normal_z
  EXPECT_EQ(load_le16(d + 28), 3);
  EXPECT_EQ(load_le_f32(d + 30), 0.25f);
  EXPECT_EQ(read_pcd(path).stamp_tst_us, 1'778'578'000'000'001);
  c.stamp_tst_us.reset();
  write_pcd(path, c, PcdFormat::kAscii);
  const std::string text = test::read_text(path);
  EXPECT_EQ(text.substr(text.find("DATA")), "DATA ascii\n1 2 3 0 0 1 9 3 0.25\n");
}

TEST(Pcd, WriterRefusesInconsistentClouds) {
  test::TempDir dir;
  PointCloud c = sample_cloud(4, false);
  c.ring = {1, 2};
  EXPECT_THROW(write_pcd(dir.path("x.pcd"), c), IoError);
}

TEST(Pcd, SkipsUnknownAndMultiCountFieldsInAnyOrder) {
  test::TempDir dir;
  const std::string path = dir.path("f.pcd");
  const std::string header =
      "# comment\nVERSION 0.7\nFIELDS rgb z _ x fpfh y intensity ring\nSIZE 4 8 1 4 4 4 1 2\nTYPE U F U F F F U U\n"
      "COUNT 1 1 3 1 2 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA binary\n";
  Bytes body;
  for (int p = 0; p < 2; ++p) {
    std::uint8_t b[8];
    store_le32(b, 0xFFFFFFFF);
    body.insert(body.end(), b, b + 4);  // rgb
    store_le_f64(b, 10.0 + p);
    body.insert(body.end(), b, b + 8);   // z (double)
    body.insert(body.end(), {7, 7, 7});  // padding
    store_le_f32(b, -1.f);
    body.insert(body.end(), b, b + 4);  // x
    body.insert(body.end(), 8, 0xEE);   // fpfh[2]
    store_le_f32(b, 0.5f);
    body.insert(body.end(), b, b + 4);  // y
    body.push_back(200);                // intensity (uchar)
    store_le16(b, static_cast<std::uint16_t>(15 - p));
    body.insert(body.end(), b, b + 2);  // ring
  }
  test::write_file(path, with_header(header, body));
  const PointCloud c = read_pcd(path);
  ASSERT_EQ(c.size(), 2U);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(-1.f, 0.5f, 11.f));
  EXPECT_EQ(c.intensity, (std::vector<float>{200.f, 200.f}));
  EXPECT_EQ(c.ring, (std::vector<std::uint16_t>{15, 14}));

  test::write_text(
      path,
      "FIELDS x y z normal_x normal_y normal_z hist t\nSIZE 4 4 4 4 4 4 4 8\nTYPE F F F F F F F F\n"
      "COUNT 1 1 1 1 1 1 3 1\nWIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA ascii\n"
      "1 2 3 0 0 1 9 9 9 0.5\nnan nan nan nan nan nan 0 0 0 0\n\n1 1 1 1 0 0 1 2 3 1e-6\n0 0 0 0 1 0 0 0 0 -1\n");
  const PointCloud o = read_pcd(path);  // organised 2x2 with a NaN point, kept as stored
  ASSERT_EQ(o.size(), 4U);
  EXPECT_TRUE(std::isnan(o.points[1].x()));
  EXPECT_EQ(o.normals[3], Eigen::Vector3f(0.f, 1.f, 0.f));
  EXPECT_EQ(o.time_s, (std::vector<double>{0.5, 0.0, 1e-6, -1.0}));
}

TEST(PcdHostile, HeaderErrors) {
  test::TempDir dir;
  const std::string path = dir.path("h.pcd");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"", "h.pcd: empty file (not a PCD file)"},
      {"VERSION .7\nWIDTH 1\n", "h.pcd:3: file ends inside the header (no DATA line)"},
      {"DATA ascii\n", "h.pcd:1: header has no FIELDS line"},
      {"FIELDS\n", "h.pcd:1: FIELDS lists no field"},
      {"FIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n", "h.pcd:5: SIZE has 2 entries for 3 fields"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F\nPOINTS 1\nDATA ascii\n", "h.pcd:5: TYPE has 2 entries for 3 fields"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1\nPOINTS 1\nDATA ascii\n", "h.pcd:6: COUNT has 2 entries"},
      {"FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nPOINTS 1\nDATA ascii\n",
       "h.pcd:5: field 'z': unsupported TYPE F with SIZE 2"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F X\nPOINTS 1\nDATA ascii\n", "field 'z': unsupported TYPE X with SIZE 4"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F FF\nPOINTS 1\nDATA ascii\n", "field 'z': bad SIZE/TYPE"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 0\nPOINTS 1\nDATA ascii\n",
       "field 'z': COUNT must be 1..1000000"},
      {"FIELDS x y q\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n", "h.pcd:5: cloud has no x, y and z fields"},
      {"FIELDS x y z x\nSIZE 4 4 4 4\nTYPE F F F F\nPOINTS 1\nDATA ascii\n", "field 'x' given twice"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n",
       "h.pcd:7: POINTS 3 is not WIDTH x HEIGHT = 2 x 2"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nDATA ascii\n", "h.pcd:4: header has neither POINTS nor WIDTH"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS -1\nDATA ascii\n",
       "h.pcd:4: expected 'POINTS <non-negative integer>'"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA zipped\n", "h.pcd:5: unknown DATA format 'zipped'"},
      {"# armap stamp_tst_us\nFIELDS x y z\n", "h.pcd:1: expected 'armap stamp_tst_us <integer microseconds>'"},
      {"# armap stamp_tst_us 1.5\n", "h.pcd:1: expected 'armap stamp_tst_us <integer microseconds>'"},
      {"# armap stamp_tst_us 1\n# armap stamp_tst_us 1\n", "h.pcd:2: a second stamp_tst_us comment"},
      {"FIELDS x y z\nCOLOR red\n", "h.pcd:2: unknown header keyword 'COLOR'"},
  };
  for (const auto& [text, expected] : cases) {
    test::write_text(path, text);
    const std::string e = error_of(path);
    EXPECT_NE(e.find(expected), std::string::npos) << "got:    " << e << "\nwanted: " << expected;
    EXPECT_EQ(e.rfind(dir.path(""), 0), 0U) << e;
  }
}

TEST(PcdHostile, DataShorterThanPoints) {
  test::TempDir dir;
  const std::string path = dir.path("d.pcd");
  test::write_file(path, with_header(xyz_header("binary", 100), Bytes(12 * 42 + 7, 0)));
  EXPECT_EQ(error_of(path), path + ": binary data truncated: 42 of 100 points complete");
  test::write_file(path, with_header(xyz_header("binary", 4'000'000'000'000'000'000ULL), Bytes(12, 0)));
  EXPECT_EQ(error_of(path), path + ": binary data truncated: 1 of 4000000000000000000 points complete");
  test::write_text(path, xyz_header("ascii", 3) + "1 2 3\n4 5 6\n");
  EXPECT_EQ(error_of(path), path + ": ascii data truncated: 2 of 3 points complete");
  test::write_text(path, xyz_header("ascii", 1) + "1 2\n");
  EXPECT_EQ(error_of(path), path + ":11: point 0: 2 values, the header declares 3");
  test::write_text(path, xyz_header("ascii", 1) + "1 2 x\n");
  EXPECT_EQ(error_of(path), path + ":11: point 0: field 'z': 'x' is not a number");
}

// What armap wrote before the stamp: t as an 8-byte double of absolute TST seconds, last. Read as
// stored, bit for bit, without a stamp.
TEST(Pcd, ReadsTheOldAbsoluteDoubleTime) {
  test::TempDir dir;
  const std::string path = dir.path("old.pcd");
  Bytes body;
  for (int i = 0; i < 3; ++i) {
    std::uint8_t b[8];
    for (float v : {1.f * static_cast<float>(i), 2.f, 3.f, 40.f}) {
      store_le_f32(b, v);
      body.insert(body.end(), b, b + 4);
    }
    store_le16(b, static_cast<std::uint16_t>(i));
    body.insert(body.end(), b, b + 2);
    store_le_f64(b, test::old_absolute_time(i));
    body.insert(body.end(), b, b + 8);
  }
  test::write_file(path, with_header("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                                     "FIELDS x y z intensity ring t\nSIZE 4 4 4 4 2 8\nTYPE F F F F U F\n"
                                     "COUNT 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n"
                                     "DATA binary\n",
                                     body));
  test::expect_old_absolute_time_cloud(read_pcd(path));
}

TEST(Pcd, WriterRefusesAbsoluteTimes) {
  test::TempDir dir;
  PointCloud c = sample_cloud(3, true);
  c.time_s[0] = -2e5;
  EXPECT_NE(test::io_error_of([&](const std::string& p) { write_pcd(p, c); }, dir.path("a.pcd"))
                .find("time -200000.000000 s of point 0 is not relative"),
            std::string::npos);
}

// PCL's binary_compressed body: u32 compressed size, u32 expanded size, LZF of the fields one
// after the other (all x, then all y, ...).
Bytes compressed_body(const Bytes& field_major, std::uint32_t claimed_expanded = 0) {
  Bytes packed(field_major.size() + 64);
  const unsigned n = lzf_compress(field_major.data(), static_cast<unsigned>(field_major.size()), packed.data(),
                                  static_cast<unsigned>(packed.size()));
  EXPECT_GT(n, 0U);
  packed.resize(n);
  Bytes b(8);
  store_le32(b.data(), n);
  store_le32(b.data() + 4, claimed_expanded != 0 ? claimed_expanded : static_cast<std::uint32_t>(field_major.size()));
  b.insert(b.end(), packed.begin(), packed.end());
  return b;
}

TEST(Pcd, ReadsBinaryCompressedFieldByField) {
  test::TempDir dir;
  const std::string path = dir.path("c.pcd");
  const std::size_t n = 500;
  // x y z F4, ring U2, a 3-count descriptor (skipped), t F8: every width and a skipped field.
  Bytes fm;
  auto put = [&fm](auto store, auto v, std::size_t size) {
    std::uint8_t b[8];
    store(b, v);
    fm.insert(fm.end(), b, b + size);
  };
  for (int f = 0; f < 3; ++f) {
    for (std::size_t i = 0; i < n; ++i) put(store_le_f32, static_cast<float>(i) * 0.5f + static_cast<float>(f), 4);
  }
  for (std::size_t i = 0; i < n; ++i) put(store_le16, static_cast<std::uint16_t>(i % 16), 2);
  for (std::size_t i = 0; i < 3 * n; ++i) put(store_le_f32, -1.f, 4);
  for (std::size_t i = 0; i < n; ++i) put(store_le_f64, static_cast<double>(i) * 1e-4, 8);
  const std::string header =
      "VERSION 0.7\nFIELDS x y z ring desc t\nSIZE 4 4 4 2 4 8\nTYPE F F F U F F\nCOUNT 1 1 1 1 3 1\n"
      "WIDTH 500\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 500\nDATA binary_compressed\n";
  test::write_file(path, with_header(header, compressed_body(fm)));
  const PointCloud c = read_pcd(path);
  ASSERT_EQ(c.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = static_cast<float>(i) * 0.5f;
    ASSERT_EQ(c.points[i], Eigen::Vector3f(x, x + 1.f, x + 2.f)) << i;
    ASSERT_EQ(c.ring[i], i % 16);
    ASSERT_EQ(c.time_s[i], static_cast<double>(i) * 1e-4);
  }
  // An empty cloud: PCL writes the two sizes (0, 0) and nothing else.
  test::write_file(path, with_header(xyz_header("binary_compressed", 0), Bytes(8, 0)));
  EXPECT_EQ(read_pcd(path).size(), 0U);
}

TEST(PcdHostile, BinaryCompressedLies) {
  test::TempDir dir;
  const std::string path = dir.path("lie.pcd");
  Bytes fm(12 * 10);
  for (std::size_t i = 0; i < fm.size(); ++i) fm[i] = static_cast<std::uint8_t>(i * 7);
  const std::string h10 = xyz_header("binary_compressed", 10);
  const std::string prefix = path + ": binary_compressed data";

  test::write_file(path, with_header(h10, Bytes{1, 2, 3}));
  EXPECT_EQ(error_of(path), prefix + ": data ends before its two size words");

  test::write_file(path, with_header(h10, compressed_body(fm, 121)));
  EXPECT_EQ(error_of(path), prefix + ": expands to 121 bytes, but POINTS 10 x 12 bytes per point need 120");

  // POINTS far beyond what a u32 expanded size can hold.
  test::write_file(path, with_header(xyz_header("binary_compressed", 1ULL << 40), compressed_body(fm)));
  EXPECT_NE(error_of(path).find(prefix + ": expands to 120 bytes, but POINTS 1099511627776"), std::string::npos);

  Bytes cut = compressed_body(fm);
  const std::uint32_t packed = load_le32(cut.data());
  cut.resize(cut.size() - 5);
  test::write_file(path, with_header(h10, cut));
  EXPECT_EQ(error_of(path), path + ": binary_compressed data truncated: " + std::to_string(packed - 5) + " of " +
                                std::to_string(packed) + " compressed bytes present");

  // 4 bytes claiming 4 GiB - 12: refused before anything is allocated.
  const std::uint64_t huge_points = 357'913'941;  // x 12 = 4294967292
  Bytes tiny(8 + 4, 0);
  store_le32(tiny.data(), 4);
  store_le32(tiny.data() + 4, static_cast<std::uint32_t>(huge_points * 12));
  test::write_file(path, with_header(xyz_header("binary_compressed", huge_points), tiny));
  EXPECT_EQ(error_of(path), prefix + ": 4 compressed bytes cannot expand to 4294967292 (LZF expands at most 88 times)");

  // A back reference before the start of the output, and a stream that expands to too little.
  Bytes bad = compressed_body(fm);
  bad[8] = 0xE0;  // first control byte: a long back reference, with nothing behind it yet
  test::write_file(path, with_header(h10, bad));
  EXPECT_EQ(error_of(path), prefix + ": LZF data is corrupt or does not expand to the 120 bytes it declares");
  Bytes shortfm(fm.begin(), fm.begin() + 60);
  Bytes half = compressed_body(shortfm, 120);
  test::write_file(path, with_header(h10, half));
  EXPECT_EQ(error_of(path), prefix + ": LZF data is corrupt or does not expand to the 120 bytes it declares");
}

// PCL's own binary_compressed files (pcl_convert_pcd_ascii_binary mode 2), and the output of
// pcl_voxel_grid (which writes binary_compressed), read back field for field.
TEST(PcdPcl, ReadsTheBinaryCompressedFilesPclWrites) {
  if (!test::have_program("pcl_convert_pcd_ascii_binary") || !test::have_program("pcl_voxel_grid")) {
    GTEST_SKIP() << "pcl_convert_pcd_ascii_binary / pcl_voxel_grid not installed (Debian package pcl-tools)";
  }
  test::TempDir dir;
  for (bool all : {false, true}) {
    PointCloud in = sample_cloud(3000, all);
    in.points[1] = in.points[2];  // PCL's ascii/binary conversions keep denormals; its voxel grid may not
    const std::string ours = dir.path("ours.pcd"), pcl = dir.path("pcl.pcd");
    write_pcd(ours, in);
    std::string out;
    ASSERT_EQ(test::run_command("pcl_convert_pcd_ascii_binary " + ours + " " + pcl + " 2 2>&1", out), 0) << out;
    ASSERT_NE(test::read_text(pcl).find("DATA binary_compressed\n"), std::string::npos);
    PointCloud got = read_pcd(pcl);
    EXPECT_FALSE(got.stamp_tst_us.has_value());  // PCL rewrites the header without our comment
    got.stamp_tst_us = in.stamp_tst_us;
    expect_equal(got, in);

    const std::string vg = dir.path("voxel.pcd");
    ASSERT_EQ(test::run_command("pcl_voxel_grid " + ours + " " + vg + " -leaf 5,5,5 2>&1", out), 0) << out;
    const PointCloud v = read_pcd(vg);
    EXPECT_GT(v.size(), 100U);
    EXPECT_LT(v.size(), in.size());
    EXPECT_EQ(point_cloud_problem(v), "");
    EXPECT_EQ(v.time_s.size(), all ? v.size() : 0U);
  }
}

// Our binary_compressed as PCL reads it: converted by PCL to ascii (mode 0) and read back equal;
// and smaller than binary for a map-like cloud (repeated normals and counts).
TEST(PcdPcl, PclReadsOurBinaryCompressed) {
  if (!test::have_program("pcl_convert_pcd_ascii_binary")) {
    GTEST_SKIP() << "pcl_convert_pcd_ascii_binary not installed (Debian package pcl-tools)";
  }
  test::TempDir dir;
  PointCloud in = sample_cloud(3000, true);
  in.points[1] = in.points[2];
  const std::string ours = dir.path("ours.pcd"), ascii = dir.path("ascii.pcd");
  write_pcd(ours, in, PcdFormat::kBinaryCompressed);
  ASSERT_NE(test::read_text(ours).find("DATA binary_compressed\n"), std::string::npos);
  std::string out;
  ASSERT_EQ(test::run_command("pcl_convert_pcd_ascii_binary " + ours + " " + ascii + " 0 2>&1", out), 0) << out;
  PointCloud got = read_pcd(ascii);
  got.stamp_tst_us = in.stamp_tst_us;
  ASSERT_EQ(got.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_NEAR((got.points[i] - in.points[i]).norm(), 0.f, 1e-3f) << i;
  EXPECT_EQ(got.observations, in.observations);
  EXPECT_EQ(got.ring, in.ring);

  PointCloud map;
  for (int i = 0; i < 20000; ++i) {
    map.points.emplace_back(0.05f * static_cast<float>(i % 200), 0.05f * static_cast<float>(i / 200), 0.0f);
    map.normals.emplace_back(0.0f, 0.0f, 1.0f);
    map.observations.push_back(3);
  }
  const std::string binary = dir.path("map.pcd"), packed = dir.path("map_c.pcd");
  write_pcd(binary, map);
  write_pcd(packed, map, PcdFormat::kBinaryCompressed);
  EXPECT_LT(std::filesystem::file_size(packed) * 2, std::filesystem::file_size(binary));
  expect_equal(read_pcd(packed), map);
}

void check_real_pcd(const std::string& path, std::size_t points, const Eigen::Vector3f& first, float first_intensity,
                    int first_ring) {
  const PointCloud c = read_pcd(path);
  ASSERT_EQ(c.size(), points);
  EXPECT_EQ(point_cloud_problem(c), "");
  EXPECT_NEAR((c.points[0] - first).norm(), 0.f, 1e-6f) << c.points[0].transpose();
  ASSERT_EQ(c.intensity.size(), points);
  EXPECT_EQ(c.intensity[0], first_intensity);
  EXPECT_TRUE(c.normals.empty());
  // nebula's uint32 time_stamp has no agreed unit across versions: deliberately not mapped.
  EXPECT_TRUE(c.time_s.empty());
  if (first_ring < 0) {
    EXPECT_TRUE(c.ring.empty());
  } else {
    ASSERT_EQ(c.ring.size(), points);
    EXPECT_EQ(c.ring[0], first_ring);
    EXPECT_LE(*std::max_element(c.ring.begin(), c.ring.end()), 15);  // 16-beam sensors: channels 0..15
  }
  for (const auto& p : c.points) ASSERT_TRUE(p.allFinite());
}

// tier4/nebula's decoded RS-Helios-16P scans: ascii, fields x y z intensity return_type channel
// azimuth elevation distance time_stamp; first values copied from the files' first data lines.
TEST(PcdRealData, Helios16pNebulaAscii) {
  ARMAP_REQUIRE_SHARED(a, "helios16p-nebula/1691031766781547066.pcd");
  check_real_pcd(a, 15258, {0.2484042f, -0.0056487122f, 0.041202806f}, 4.f, 13);
  ARMAP_REQUIRE_SHARED(b, "helios16p-nebula/1691031766880833506.pcd");
  check_real_pcd(b, 15795, {0.27652666f, -0.015790271f, 0.037861794f}, 5.f, 12);
  ARMAP_REQUIRE_SHARED(c, "helios16p-nebula/1691031766980937333.pcd");
  check_real_pcd(c, 15786, {0.28885338f, -0.016541122f, 0.039793521f}, 5.f, 12);
  ARMAP_REQUIRE_SHARED(d, "helios16p-nebula/1691031767081713313.pcd");
  check_real_pcd(d, 15708, {0.29378295f, -0.016860768f, 0.04056621f}, 5.f, 12);
}

// nebula's VLP-16 decoder ground truth: binary, 32-byte records. Every point is compared with a
// decode done here by hand from the documented layout (x y z F4, intensity U1, return_type U1,
// channel U2, ...), so the generic field walker is checked against the fixed layout.
TEST(PcdRealData, Vlp16NebulaBinary) {
  ARMAP_REQUIRE_SHARED(path, "vlp16-nebula/1673400472138016708.pcd");
  check_real_pcd(path, 14831, {0.96583873f, -0.0052257418f, 0.016859025f}, 100.f, 8);
  const Bytes raw = test::read_file(path);
  const std::string marker = "DATA binary\n";
  const auto at = std::search(raw.begin(), raw.end(), marker.begin(), marker.end()) - raw.begin() +
                  static_cast<std::ptrdiff_t>(marker.size());
  ASSERT_EQ(raw.size() - static_cast<std::size_t>(at), 14831U * 32U);
  const PointCloud c = read_pcd(path);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const std::uint8_t* r = raw.data() + at + i * 32;
    ASSERT_EQ(c.points[i], Eigen::Vector3f(load_le_f32(r), load_le_f32(r + 4), load_le_f32(r + 8))) << i;
    ASSERT_EQ(c.intensity[i], r[12]);
    ASSERT_EQ(c.ring[i], load_le16(r + 14));
  }
}

// koide3/fast_gicp's scan pair: binary x y z intensity, all float.
TEST(PcdRealData, FastGicpScanPairBinary) {
  ARMAP_REQUIRE_SHARED(a, "scanpair-fast-gicp/251370668.pcd");
  check_real_pcd(a, 69088, {0.0031398917f, 2.570035f, -1.5241568f}, 68.f, -1);
  ARMAP_REQUIRE_SHARED(b, "scanpair-fast-gicp/251371071.pcd");
  const PointCloud c = read_pcd(b);
  EXPECT_EQ(c.size(), 69792U);
}

TEST(PcdHostile, RandomInputNeverCrashes) {
  test::TempDir dir;
  const std::string path = dir.path("r.pcd");
  std::mt19937_64 rng(31);
  int clean = 0, errors = 0;
  Bytes fm(12 * 5);
  for (auto& v : fm) v = static_cast<std::uint8_t>(rng() % 4);
  const Bytes good_lzf = compressed_body(fm);
  for (int i = 0; i < 3000; ++i) {
    Bytes b;
    if (i % 6 == 0) {
      b = test::random_bytes(rng, rng() % 400);
    } else if (i % 6 >= 4) {
      // binary_compressed: sizes and LZF stream damaged (or random) behind a valid header
      b = with_header(xyz_header("binary_compressed", 5), good_lzf);
      const std::size_t body = b.size() - good_lzf.size();
      for (int k = 0, hits = 1 + static_cast<int>(rng() % 3); k < hits; ++k) {
        b[body + rng() % good_lzf.size()] = static_cast<std::uint8_t>(rng());
      }
      if (i % 6 == 5) b.resize(body + rng() % (good_lzf.size() + 1));
    } else {
      const bool ascii = i % 6 == 1;
      const std::string h = xyz_header(ascii ? "ascii" : "binary", 1 + rng() % 5);
      b = test::damaged_file(rng, h, 80, ascii ? "0123456789 .-\nnae" : "");
    }
    test::write_file(path, b);
    try {
      const PointCloud c = read_pcd(path);
      ASSERT_EQ(point_cloud_problem(c), "");
      ++clean;
    } catch (const IoError&) {
      ++errors;
    }
  }
  EXPECT_GT(clean, 50);
  EXPECT_GT(errors, 100);
}

}  // namespace
}  // namespace armap::io
