#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "armap/io/byte_order.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/ply.hpp"
#include "io_test_util.hpp"

namespace armap::io {
namespace {

using Bytes = std::vector<std::uint8_t>;

using test::expect_equal;
using test::sample_cloud;
using test::with_header;

std::string error_of(const std::string& path) { return test::io_error_of(read_ply, path); }


TEST(Ply, RoundTripInEveryFormat) {
  test::TempDir dir;
  for (auto format : {PlyFormat::kBinaryLittleEndian, PlyFormat::kBinaryBigEndian, PlyFormat::kAscii}) {
    for (bool all : {false, true}) {
      const PointCloud in = sample_cloud(1000, all);
      const std::string path = dir.path("c.ply");
      write_ply(path, in, format);
      expect_equal(read_ply(path), in);
    }
  }
  const std::string path = dir.path("empty.ply");
  write_ply(path, PointCloud{});
  EXPECT_EQ(read_ply(path).size(), 0U);
}

TEST(Ply, WrittenHeaderAndBinaryLayout) {
  test::TempDir dir;
  const std::string path = dir.path("map.ply");
  PointCloud c;
  c.points = {{1.f, 2.f, 3.f}};
  c.ring = {7};
  c.time_s = {0.5};
  c.stamp_tst_us = 1'778'578'000'123'456;
  write_ply(path, c);
  // uint16, not ushort: Open3D's tensor reader skips a ushort property.
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment written by armap\n"
      "comment armap stamp_tst_us 1778578000123456 (2026-05-12T09:26:40.123456Z; t = float32 seconds from it)\n"
      "element vertex 1\n"
      "property float x\nproperty float y\nproperty float z\nproperty uint16 ring\nproperty float t\nend_header\n";
  const Bytes b = test::read_file(path);
  ASSERT_EQ(b.size(), header.size() + 12 + 2 + 4);
  EXPECT_EQ(std::string(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(header.size())), header);
  const std::uint8_t* d = b.data() + header.size();
  EXPECT_EQ(load_le_f32(d), 1.f);
  EXPECT_EQ(load_le_f32(d + 8), 3.f);
  EXPECT_EQ(load_le16(d + 12), 7);
  EXPECT_EQ(load_le_f32(d + 14), 0.5f);
  EXPECT_EQ(read_ply(path).stamp_tst_us, 1'778'578'000'123'456);
}

TEST(Ply, WriterRefusesAbsoluteTimes) {
  test::TempDir dir;
  PointCloud c = sample_cloud(3, true);
  c.time_s[2] = 1'778'578'000.5;  // TST seconds: float32 would make every point the same instant
  const std::string path = dir.path("abs.ply");
  EXPECT_NE(test::io_error_of([&](const std::string& p) { write_ply(p, c); }, path)
                .find("time 1778578000.500000 s of point 2 is not relative"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(PlyHostile, BadStampComment) {
  test::TempDir dir;
  const std::string path = dir.path("s.ply");
  const std::string xyz = "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  test::write_text(path, "ply\nformat ascii 1.0\ncomment armap stamp_tst_us soon\n" + xyz);
  EXPECT_EQ(error_of(path), path + ":3: expected 'armap stamp_tst_us <integer microseconds>' in the comment");
  test::write_text(path, "ply\nformat ascii 1.0\ncomment armap stamp_tst_us 1\ncomment armap stamp_tst_us 2\n" + xyz);
  EXPECT_EQ(error_of(path), path + ":4: a second stamp_tst_us comment");
  test::write_text(path, "ply\nformat ascii 1.0\ncomment armap was here\ncomment stamp_tst_us 5\n" + xyz);
  EXPECT_FALSE(read_ply(path).stamp_tst_us.has_value());  // other comments are just comments
}

TEST(Ply, WriterRefusesInconsistentClouds) {
  test::TempDir dir;
  PointCloud c = sample_cloud(10, true);
  c.intensity.pop_back();
  const std::string path = dir.path("bad.ply");
  try {
    write_ply(path, c);
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot write cloud: 9 intensity values for 10 points");
  }
  EXPECT_FALSE(std::filesystem::exists(path));  // checked before the file is created
  EXPECT_EQ(point_cloud_problem(sample_cloud(10, true)), "");
}

// Files as other tools write them: any property order and type, extra properties, list
// properties, and other elements before and after the vertices.
TEST(Ply, AsciiWithArbitraryOrderTypesAndExtraElements) {
  test::TempDir dir;
  const std::string path = dir.path("a.ply");
  test::write_text(path,
                   "ply\r\n"
                   "format ascii 1.0\r\n"
                   "comment made by hand\r\n"
                   "obj_info nothing\r\n"
                   "element camera 2\r\n"
                   "property float view_x\r\n"
                   "property list uchar int ids\r\n"
                   "element vertex 2\r\n"
                   "property uchar intensity\r\n"
                   "property double z\r\n"
                   "property float x\r\n"
                   "property list uint8 float extra\r\n"
                   "property int y\r\n"
                   "property ushort channel\r\n"
                   "property uchar red\r\n"
                   "property float time\r\n"
                   "property int t_unknown_unit\r\n"
                   "element face 1\r\n"
                   "property list uchar int vertex_indices\r\n"
                   "end_header\r\n"
                   "0.5 2 1 2 3\r\n"
                   "1.5 0\r\n"
                   "200 3.25 -1.5 2 9 9 -7 15 255 0.125 99\r\n"
                   "0 0 0 0 0 0 0 1e-3 0\r\n"
                   "3 0 1 2\r\n");
  const PointCloud c = read_ply(path);
  ASSERT_EQ(c.size(), 2U);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(-1.5f, -7.f, 3.25f));
  EXPECT_EQ(c.intensity, (std::vector<float>{200.f, 0.f}));
  EXPECT_EQ(c.ring, (std::vector<std::uint16_t>{15, 0}));
  EXPECT_EQ(c.time_s, (std::vector<double>{0.125, static_cast<double>(1e-3f)}));  // a float property is a float
  EXPECT_TRUE(c.normals.empty());
}

struct BinaryBuilder {
  bool big = false;
  Bytes b;
  template <typename T>
  void put(T v) {
    std::uint8_t tmp[8];
    if constexpr (sizeof(T) == 1) {
      tmp[0] = static_cast<std::uint8_t>(v);
    } else if constexpr (std::is_same_v<T, float>) {
      big ? store_be_f32(tmp, v) : store_le_f32(tmp, v);
    } else if constexpr (std::is_same_v<T, double>) {
      big ? store_be_f64(tmp, v) : store_le_f64(tmp, v);
    } else if constexpr (sizeof(T) == 2) {
      big ? store_be16(tmp, static_cast<std::uint16_t>(v)) : store_le16(tmp, static_cast<std::uint16_t>(v));
    } else {
      big ? store_be32(tmp, static_cast<std::uint32_t>(v)) : store_le32(tmp, static_cast<std::uint32_t>(v));
    }
    b.insert(b.end(), tmp, tmp + sizeof(T));
  }
};

// What armap wrote before the stamp: ushort ring and double t in absolute TST seconds. Read as
// stored, bit for bit, and without a stamp.
TEST(Ply, ReadsTheOldAbsoluteDoubleTime) {
  test::TempDir dir;
  const std::string path = dir.path("old.ply");
  BinaryBuilder d;
  for (int i = 0; i < 3; ++i) {
    for (float v : {1.f * static_cast<float>(i), 2.f, 3.f, 40.f}) d.put<float>(v);
    d.put<std::uint16_t>(static_cast<std::uint16_t>(i));
    d.put<double>(test::old_absolute_time(i));
  }
  test::write_file(path, with_header("ply\nformat binary_little_endian 1.0\ncomment written by armap\n"
                                     "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                     "property float intensity\nproperty ushort ring\nproperty double t\nend_header\n",
                                     d.b));
  test::expect_old_absolute_time_cloud(read_ply(path));
}


TEST(Ply, BinaryBigEndianWithListsInTheVertexAndElementsAround) {
  test::TempDir dir;
  const std::string header =
      "ply\nformat binary_big_endian 1.0\n"
      "element meta 1\nproperty list uchar short tags\nproperty char flag\n"
      "element vertex 2\n"
      "property double x\nproperty double y\nproperty double z\nproperty char flag\n"
      "property list uchar int16 neighbours\nproperty float normal_x\nproperty float normal_y\n"
      "property float normal_z\nproperty float intensity\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  BinaryBuilder d;
  d.big = true;
  d.put<std::uint8_t>(2);  // meta: 2 tags
  d.put<std::int16_t>(-1);
  d.put<std::int16_t>(300);
  d.put<std::int8_t>(-3);
  for (int v = 0; v < 2; ++v) {
    d.put<double>(0.1 * (v + 1));
    d.put<double>(-2.0);
    d.put<double>(1e3);
    d.put<std::int8_t>(-1);
    d.put<std::uint8_t>(static_cast<std::uint8_t>(v));  // v neighbours
    for (int k = 0; k < v; ++k) d.put<std::int16_t>(static_cast<std::int16_t>(k));
    d.put<float>(0.f);
    d.put<float>(0.f);
    d.put<float>(1.f);
    d.put<float>(42.f);
  }
  d.put<std::uint8_t>(3);
  for (int k = 0; k < 3; ++k) d.put<std::int32_t>(k);
  const std::string path = dir.path("be.ply");
  test::write_file(path, with_header(header, d.b));
  const PointCloud c = read_ply(path);
  ASSERT_EQ(c.size(), 2U);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(0.1f, -2.f, 1000.f));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(0.2f, -2.f, 1000.f));
  EXPECT_EQ(c.normals[1], Eigen::Vector3f(0.f, 0.f, 1.f));
  EXPECT_EQ(c.intensity, (std::vector<float>{42.f, 42.f}));
  EXPECT_TRUE(c.ring.empty());
}

TEST(Ply, BinaryLittleEndianAllScalarTypes) {
  test::TempDir dir;
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
      "property int8 a\nproperty uint8 b\nproperty int16 c\nproperty uint16 ring\nproperty int32 x\n"
      "property uint32 y\nproperty float32 z\nproperty float64 timestamp\nproperty short intensity\nend_header\n";
  BinaryBuilder d;
  d.put<std::int8_t>(-128);
  d.put<std::uint8_t>(255);
  d.put<std::int16_t>(-32768);
  d.put<std::uint16_t>(65535);
  d.put<std::int32_t>(-2'000'000);
  d.put<std::uint32_t>(4'000'000'000U);
  d.put<float>(-0.25f);
  d.put<double>(1'700'000'000.000001);
  d.put<std::int16_t>(-5);
  const std::string path = dir.path("le.ply");
  test::write_file(path, with_header(header, d.b));
  const PointCloud c = read_ply(path);
  ASSERT_EQ(c.size(), 1U);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(-2e6f, 4e9f, -0.25f));
  EXPECT_EQ(c.ring[0], 65535);
  EXPECT_EQ(c.time_s[0], 1'700'000'000.000001);
  EXPECT_EQ(c.intensity[0], -5.f);
}

TEST(PlyHostile, HeaderErrorsNameFileAndLine) {
  test::TempDir dir;
  const std::string path = dir.path("h.ply");
  const std::string v = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"", "h.ply: empty file (not a PLY file)"},
      {"PLY\n", "h.ply:1: not a PLY file: first line is 'PLY', expected 'ply'"},
      {"\x89PNG\r\n", "h.ply:1: not a PLY file: first line is '\\x89PNG\\x0d'"},
      {"ply\n" + v + "end_header\n", "h.ply:6: header has no 'format' line"},
      {"ply\nformat binary 1.0\n", "h.ply:2: unknown format 'binary'"},
      {"ply\nformat ascii 2.0\n", "h.ply:2: unsupported PLY version '2.0'"},
      {"ply\nformat ascii\n", "h.ply:2: expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'"},
      {"ply\nformat ascii 1.0\nelement vertex many\n", "h.ply:3: expected 'element <name> <count>'"},
      {"ply\nformat ascii 1.0\nelement vertex -1\n", "h.ply:3: expected 'element <name> <count>'"},
      {"ply\nformat ascii 1.0\nproperty float x\n", "h.ply:3: property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n", "h.ply:4: unknown property type 'real'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\n",
       "h.ply:4: list count type 'float' is not an integer type"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float\n", "h.ply:4: expected 'property <type> <name>'"},
      {"ply\nformat ascii 1.0\nvertices 3\n", "h.ply:3: unknown header keyword 'vertices'"},
      {"ply\nformat ascii 1.0\n" + v, "h.ply:7: file ends inside the header (no 'end_header')"},
      {"ply\nformat ascii 1.0\nelement face 0\nend_header\n", "h.ply: no 'element vertex' in the header"},
      {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nend_header\n",
       "h.ply:3: vertex element has no x, y and z fields"},
      {"ply\nformat ascii 1.0\n" + v + "property float nx\nend_header\n",
       "h.ply:3: vertex element has normal given only partly (need all of nx ny nz)"},
      {"ply\nformat ascii 1.0\n" + v + "property double x\nend_header\n", "h.ply:3: vertex field 'x' given twice"},
      {"ply\nformat ascii 1.0\n" + v + "property ushort ring\nproperty uchar channel\nend_header\n",
       "h.ply:3: vertex field 'channel' given twice (or under two names)"},
  };
  for (const auto& [text, expected] : cases) {
    test::write_text(path, text);
    const std::string e = error_of(path);
    EXPECT_NE(e.find(expected), std::string::npos) << "got:    " << e << "\nwanted: " << expected;
    EXPECT_EQ(e.rfind(dir.path(""), 0), 0U) << e;  // starts with the full path
  }
}

TEST(PlyHostile, VertexCountLargerThanTheData) {
  test::TempDir dir;
  const std::string path = dir.path("lie.ply");
  const std::string xyz = "property float x\nproperty float y\nproperty float z\nend_header\n";
  test::write_file(
      path, with_header("ply\nformat binary_little_endian 1.0\nelement vertex 1000\n" + xyz, Bytes(12 * 10 + 5, 0)));
  EXPECT_EQ(error_of(path), path + ": binary data of element 'vertex' truncated: 10 of 1000 vertices complete");
  // A count near 2^64 must fail on arithmetic, not on an allocation of exabytes.
  test::write_file(path, with_header("ply\nformat binary_big_endian 1.0\nelement vertex 18446744073709551615\n" + xyz,
                                     Bytes(24, 0)));
  EXPECT_EQ(error_of(path),
            path + ": binary data of element 'vertex' truncated: 2 of 18446744073709551615 vertices complete");
  test::write_text(path, "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + "1 2 3\n4 5 6\n");
  EXPECT_EQ(error_of(path), path + ": ascii data of element 'vertex' truncated: 2 of 3 vertices complete");
  test::write_text(path, "ply\nformat ascii 1.0\nelement vertex 1000000000000\n" + xyz + "1 2 3\n");
  EXPECT_EQ(error_of(path), path + ": ascii data of element 'vertex' truncated: 1 of 1000000000000 vertices complete");
}

TEST(PlyHostile, ElementBeforeTheVerticesShorterThanDeclared) {
  test::TempDir dir;
  const std::string path = dir.path("lie.ply");
  test::write_file(path,
                   with_header("ply\nformat binary_little_endian 1.0\nelement camera 1000000\nproperty double f\n"
                               "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
                               Bytes(100, 0)));
  EXPECT_EQ(error_of(path), path + ": binary data of element 'camera' truncated: 12 of 1000000 elements complete");
  test::write_file(path,
                   with_header("ply\nformat binary_little_endian 1.0\nelement meta 5\nproperty list uchar int v\n"
                               "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
                               Bytes{1, 0, 0, 0, 0, 200}));  // the second list claims 200 ints
  EXPECT_EQ(error_of(path), path + ": binary data of element 'meta' truncated: 1 of 5 elements complete");
}

TEST(PlyHostile, BadAsciiValues) {
  test::TempDir dir;
  const std::string path = dir.path("v.ply");
  const std::string h =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  test::write_text(path, h + "end_header\n1 2\n");
  EXPECT_EQ(error_of(path), path + ":8: vertex 0: fewer values than the header's properties");
  test::write_text(path, h + "end_header\n1 2 3 4\n");
  EXPECT_EQ(error_of(path), path + ":8: vertex 0: more values than the header's properties");
  test::write_text(path, h + "end_header\n1 two 3\n");
  EXPECT_EQ(error_of(path), path + ":8: vertex 0: property 'y': 'two' is not a number");
  for (const char* ring : {"-1", "65536", "1.5", "nan"}) {
    test::write_text(path, h + "property ushort ring\nend_header\n1 2 3 " + ring + "\n");
    EXPECT_EQ(error_of(path), path + ": vertex 0: ring value not an integer in 0..65535") << ring;
  }
  test::write_text(path, h + "end_header\nnan inf -inf\n");  // non-finite coordinates are data, kept
  const PointCloud c = read_ply(path);
  EXPECT_TRUE(std::isnan(c.points[0].x()));
  EXPECT_TRUE(std::isinf(c.points[0].z()));
}

TEST(PlyHostile, RandomInputNeverCrashes) {
  test::TempDir dir;
  const std::string path = dir.path("r.ply");
  std::mt19937_64 rng(5);
  const std::vector<std::string> headers{
      // fixed-size vertices: random bodies of 52+ bytes parse, shorter ones are truncated
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar intensity\nend_header\n",
      "ply\nformat binary_little_endian 1.0\nelement vertex 7\nproperty float x\nproperty float y\n"
      "property float z\nproperty list uchar int n\nproperty ushort ring\nend_header\n",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property list uchar float n\nend_header\n",
      "ply\nformat binary_big_endian 1.0\nelement f 2\nproperty list uint int i\nelement vertex 2\n"
      "property double x\nproperty double y\nproperty double z\nend_header\n",
  };
  int clean = 0, errors = 0;
  for (int i = 0; i < 2000; ++i) {
    Bytes b;
    if (i % 4 == 0) {
      b = test::random_bytes(rng, rng() % 400);
    } else {
      const std::string& h = headers[i % 2 == 1 ? 0 : rng() % headers.size()];
      b = test::damaged_file(rng, h, 200, h.find("ascii") != std::string::npos ? "0123456789 .-\n" : "");
    }
    test::write_file(path, b);
    try {
      const PointCloud c = read_ply(path);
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
