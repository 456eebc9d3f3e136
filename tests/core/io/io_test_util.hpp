// Helpers shared by the armap_io tests: a scratch directory, whole-file I/O, the real-data folder,
// the message a reader throws, and the sample cloud and comparison of the PLY and PCD tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "armap/io/io_error.hpp"
#include "armap/io/point_cloud.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::io::test {

// A fresh directory per test, removed afterwards.
struct TempDir : ::armap::test::ScratchDir {
  TempDir() : ScratchDir("armap-io") {}
};

using ::armap::test::read_file;
using ::armap::test::read_text;
using ::armap::test::write_file;
using ::armap::test::write_text;

// The bytes of a text header followed by a binary body.
inline std::vector<std::uint8_t> with_header(const std::string& header, const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> b(header.begin(), header.end());
  b.insert(b.end(), body.begin(), body.end());
  return b;
}

// The message of the IoError that read(path) throws, or "" when it reads the file cleanly.
template <typename Read>
std::string io_error_of(Read read, const std::string& path) {
  try {
    read(path);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

// n random points (seeded by n), with normals, intensity, ring, observations, time and stamp when
// all_fields.
// Times are float32 seconds from the stamp (what the files store) with sub-microsecond parts and
// point 1 holds float extremes (denormal, -0, near FLT_MAX), so a lossy text or binary path shows.
inline PointCloud sample_cloud(std::size_t n, bool all_fields) {
  std::mt19937 rng(static_cast<unsigned>(n));
  std::uniform_real_distribution<float> u(-50.f, 50.f);
  PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(u(rng), u(rng), u(rng) * 1e-3f);
    if (all_fields) {
      c.normals.push_back(Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized());
      c.intensity.push_back(std::abs(u(rng)));
      c.ring.push_back(static_cast<std::uint16_t>(i % 16));
      c.observations.push_back(i == 0 ? 0xFFFFFFFFu : static_cast<std::uint32_t>(rng() % 5000));
      c.time_s.push_back(static_cast<double>(static_cast<float>(static_cast<double>(i) * 1.234567e-6 - 1e-3)));
    }
  }
  if (all_fields) c.stamp_tst_us = 1'778'578'000'123'456;
  if (n > 2) c.points[1] = Eigen::Vector3f(std::numeric_limits<float>::denorm_min(), -0.0f, 3.4e38f);
  return c;
}

// Every field exactly equal: the cloud formats must keep floats bit for bit.
inline void expect_equal(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]) << i;
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.intensity, b.intensity);
  EXPECT_EQ(a.ring, b.ring);
  EXPECT_EQ(a.observations, b.observations);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.stamp_tst_us, b.stamp_tst_us);
}

// The cloud armap wrote before the stamp, as the old-format tests lay it out: 3 points, rings
// 0 1 2, t = old_absolute_time(i), an 8-byte double of absolute TST seconds. It must read back
// as stored, bit for bit, and without a stamp.
inline double old_absolute_time(int i) { return 1'778'578'000.0000002 + i * 5.5e-5; }
inline void expect_old_absolute_time_cloud(const PointCloud& c) {
  ASSERT_EQ(c.size(), 3U);
  EXPECT_FALSE(c.stamp_tst_us.has_value());
  EXPECT_EQ(c.ring, (std::vector<std::uint16_t>{0, 1, 2}));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c.time_s[static_cast<std::size_t>(i)], old_absolute_time(i));
}

// The real third-party data (ARMAP_SHARED_DATA, set by armap_test), or "" when unavailable.
inline std::string shared_data(const std::string& relative) {
  const char* root = std::getenv("ARMAP_SHARED_DATA");
  if (root == nullptr || *root == '\0') return {};
  const std::filesystem::path p = std::filesystem::path(root) / relative;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

#define ARMAP_REQUIRE_SHARED(var, relative)                         \
  const std::string var = ::armap::io::test::shared_data(relative); \
  if (var.empty())                                                  \
  GTEST_SKIP() << "real data " << (relative) << " not found (set ARMAP_SHARED_DATA to shared/data/real)"

inline std::vector<std::uint8_t> random_bytes(std::mt19937_64& rng, std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (auto& b : v) b = static_cast<std::uint8_t>(rng());
  return v;
}

// A damaged text-header file for the hostile-input tests: `header` with one byte overwritten one
// time in three, then fewer than max_body random bytes, mapped onto `alphabet` unless it is empty
// (so that a text body is mostly digits and separators).
inline std::vector<std::uint8_t> damaged_file(std::mt19937_64& rng, const std::string& header, std::size_t max_body,
                                              std::string_view alphabet) {
  std::vector<std::uint8_t> b(header.begin(), header.end());
  if (rng() % 3 == 0) b[rng() % b.size()] = static_cast<std::uint8_t>(rng());
  std::vector<std::uint8_t> body = random_bytes(rng, rng() % max_body);
  if (!alphabet.empty()) {
    for (auto& ch : body) ch = static_cast<std::uint8_t>(alphabet[ch % alphabet.size()]);
  }
  b.insert(b.end(), body.begin(), body.end());
  return b;
}

// Runs a command, returning its exit status and standard output.
inline int run_command(const std::string& command, std::string& out) {
  out.clear();
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return -1;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline bool have_program(const std::string& name) {
  std::string out;
  return run_command("command -v " + name + " 2>/dev/null", out) == 0 && !out.empty();
}

}  // namespace armap::io::test
