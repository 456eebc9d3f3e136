#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "armap/types/time.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/tum.hpp"
#include "io_test_util.hpp"

namespace armap::io {
namespace {

std::string error_of(const std::string& path) { return test::io_error_of(read_tum, path); }

TumPose pose(double t, double x, double y, double z, const Eigen::Quaterniond& q) {
  return {t, Pose3d(q, Eigen::Vector3d(x, y, z))};
}

TEST(Tum, LineFormatIsTxyzQxQyQzQw) {
  const Eigen::Quaterniond q(0.5, 0.5, -0.5, 0.5);  // w x y z
  EXPECT_EQ(format_tum_line(pose(1'700'000'000.123456, 1.5, -2.25, 0.001, q)),
            "1700000000.123456 1.5 -2.25 0.001 0.5 -0.5 0.5 0.5");
  EXPECT_EQ(format_tum_line(pose(0.0, 0, 0, 0, Eigen::Quaterniond::Identity())), "0.000000 0 0 0 0 0 0 1");
}

TEST(Tum, TimeIsTheExactMicrosecond) {
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  auto time_of = [&](double t) {
    const std::string line = format_tum_line(pose(t, 0, 0, 0, id));
    return line.substr(0, line.find(' '));
  };
  // A TST stamp through its double (what tst_to_seconds gives) prints as the stamp itself.
  for (const std::int64_t us : {1'778'578'000'123'456LL, 1'778'578'000'000'001LL, 1'778'578'099'999'999LL}) {
    const std::string want = std::to_string(us / 1'000'000) + "." + std::to_string(us % 1'000'000 + 1'000'000).substr(1);
    EXPECT_EQ(time_of(static_cast<double>(us) * 1e-6), want) << us;
  }
  EXPECT_EQ(time_of(0.0000004), "0.000000");  // rounded to the microsecond
  EXPECT_EQ(time_of(0.0000006), "0.000001");
  EXPECT_EQ(time_of(-1.5), "-1.500000");
  EXPECT_EQ(time_of(-0.000002), "-0.000002");
  EXPECT_EQ(time_of(12.0), "12.000000");
}

TEST(Tum, ReadsOldNineDecimalAndOtherToolsTimes) {
  test::TempDir dir;
  const std::string path = dir.path("t.tum");
  // armap wrote 9 decimals before; evo and the TUM scripts write 4 to 9.
  test::write_text(path,
                   "1778578000.123456001 0 0 0 0 0 0 1\n1778578000.2234 0 0 0 0 0 0 1\n1778578000.323456 0 0 0 0 0 0 1\n");
  const auto poses = read_tum(path);
  ASSERT_EQ(poses.size(), 3U);
  EXPECT_EQ(seconds_to_tst(poses[0].t_s), 1'778'578'000'123'456);
  EXPECT_EQ(seconds_to_tst(poses[1].t_s), 1'778'578'000'223'400);
  EXPECT_EQ(seconds_to_tst(poses[2].t_s), 1'778'578'000'323'456);
}

TEST(Tum, QuaternionsAreWrittenNormalised) {
  TumPose p;
  p.t_s = 1;
  // Pose3d normalises too; the line must hold a unit quaternion whatever the pose was built from.
  p.pose = Pose3d(Eigen::Quaterniond(2.0, 0.0, 0.0, 2.0), Eigen::Vector3d::Zero());
  const std::string line = format_tum_line(p);
  double v[8];
  std::istringstream in(line);
  for (double& d : v) in >> d;
  EXPECT_NEAR(std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]), 1.0, 1e-15);
  EXPECT_NEAR(v[6], std::sqrt(0.5), 1e-15);
}

TEST(Tum, RoundTripIsExact) {
  test::TempDir dir;
  const std::string path = dir.path("trajectory.tum");
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-100, 100);
  std::vector<TumPose> in;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    in.push_back(pose(tst_to_seconds(1'700'000'000'000'000 + i * 5'000 + i % 7), u(rng), u(rng), u(rng) * 1e-7, q));
  }
  write_tum(path, in);
  const std::vector<TumPose> out = read_tum(path);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    // t is written as whole microseconds: the TST stamp comes back exactly.
    EXPECT_EQ(seconds_to_tst(out[i].t_s), seconds_to_tst(in[i].t_s));
    EXPECT_NEAR(out[i].t_s, in[i].t_s, 2.4e-7);  // at most one ulp at 1.7e9 s
    EXPECT_EQ(out[i].pose.translation(), in[i].pose.translation());
    // Components are written exactly; re-normalising a unit quaternion moves it by <= 1 ulp.
    EXPECT_NEAR(out[i].pose.rotation().angularDistance(in[i].pose.rotation()), 0.0, 1e-14);
  }
}

TEST(Tum, ReadsCommentsBlankLinesTabsAndCrlf) {
  test::TempDir dir;
  const std::string path = dir.path("t.tum");
  test::write_text(path,
                   "# timestamp tx ty tz qx qy qz qw\n"
                   "\n"
                   "1.0 1 2 3 0 0 0 1\r\n"
                   "   # indented comment\n"
                   "2.5\t4\t5\t6\t0\t0\t1\t0\n"
                   "3 +1 -1e-3 6.5E2 0 0 0 2\n");  // +sign, exponents, non-unit quaternion
  const auto poses = read_tum(path);
  ASSERT_EQ(poses.size(), 3U);
  EXPECT_EQ(poses[0].t_s, 1.0);
  EXPECT_EQ(poses[0].pose.translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(poses[1].t_s, 2.5);
  EXPECT_NEAR(poses[1].pose.rotation().z(), 1.0, 1e-15);
  EXPECT_EQ(poses[2].pose.translation(), Eigen::Vector3d(1, -1e-3, 650));
  EXPECT_NEAR(poses[2].pose.rotation().w(), 1.0, 1e-15);  // normalised on reading
}

TEST(Tum, EmptyAndCommentOnlyFilesHaveNoPoses) {
  test::TempDir dir;
  const std::string path = dir.path("t.tum");
  test::write_text(path, "");
  EXPECT_TRUE(read_tum(path).empty());
  test::write_text(path, "# nothing yet\n");
  EXPECT_TRUE(read_tum(path).empty());
}

TEST(Tum, MalformedLinesNameFileAndLine) {
  test::TempDir dir;
  const std::string path = dir.path("traj.tum");
  const std::string expected = "expected 8 numbers 't x y z qx qy qz qw'";
  test::write_text(path, "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  EXPECT_EQ(error_of(path), path + ":2: " + expected + ", found 7 fields");
  test::write_text(path, "1 0 0 0 0 0 0 1 9\n");
  EXPECT_EQ(error_of(path), path + ":1: " + expected + ", found 9 fields");
  test::write_text(path, "# c\n1 0 0 zero 0 0 0 1\n");
  EXPECT_EQ(error_of(path), path + ":2: " + expected + ", field 4 'zero' is not a number");
  test::write_text(path, "1 0 0 0 0 0 0 1x\n");
  EXPECT_EQ(error_of(path), path + ":1: " + expected + ", field 8 '1x' is not a number");
  test::write_text(path, "1,0,0,0,0,0,0,1\n");
  EXPECT_NE(error_of(path).find("found 1 fields"), std::string::npos);
}

TEST(Tum, NonFiniteValuesAreErrors) {
  test::TempDir dir;
  const std::string path = dir.path("traj.tum");
  test::write_text(path, "1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n");
  EXPECT_EQ(error_of(path), path + ":2: field 2 is not finite (nan)");
  test::write_text(path, "inf 0 0 0 0 0 0 1\n");
  EXPECT_EQ(error_of(path), path + ":1: field 1 is not finite (inf)");
  test::write_text(path, "1 0 0 0 0 0 0 -NaN\n");
  EXPECT_NE(error_of(path).find(":1: field 8 is not finite"), std::string::npos);
  test::write_text(path, "1 0 0 0 0 0 0 1e999\n");  // overflows to inf: from_chars reports out of range
  EXPECT_NE(error_of(path).find(":1: "), std::string::npos);
}

TEST(Tum, ZeroQuaternionIsAnError) {
  test::TempDir dir;
  const std::string path = dir.path("traj.tum");
  test::write_text(path, "1 0 0 0 0 0 0 0\n");
  EXPECT_EQ(error_of(path), path + ":1: quaternion (qx qy qz qw) is zero");
}

TEST(Tum, UnterminatedLastLine) {
  test::TempDir dir;
  const std::string path = dir.path("traj.tum");
  // A complete pose without the final newline (common in files from other tools) is kept...
  test::write_text(path, "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1");
  {
    TumReader r(path);
    TumPose p;
    int n = 0;
    while (r.next(p)) ++n;
    EXPECT_EQ(n, 2);
    EXPECT_EQ(r.truncated_tail_bytes(), 0U);
  }
  // ...one cut mid-write is the truncated tail, dropped and counted.
  test::write_text(path, "1 0 0 0 0 0 0 1\n2 0 0 0 0.");
  TumReader r(path);
  TumPose p;
  int n = 0;
  while (r.next(p)) ++n;
  EXPECT_EQ(n, 1);
  EXPECT_EQ(r.records(), 1U);
  EXPECT_EQ(r.truncated_tail_bytes(), 10U);  // "2 0 0 0 0."
}

TEST(Tum, WriterAppendsAndRefusesNonFinitePoses) {
  test::TempDir dir;
  const std::string path = dir.path("odom.tum");
  TumWriter w(path);
  w.write(pose(1, 1, 2, 3, Eigen::Quaterniond::Identity()));
  w.sync();
  EXPECT_EQ(test::read_text(path), "# t x y z qx qy qz qw\n1.000000 1 2 3 0 0 0 1\n");
  TumPose bad = pose(2, 0, 0, 0, Eigen::Quaterniond::Identity());
  bad.t_s = std::nan("");
  try {
    w.write(bad);
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": pose 2: TUM pose has a non-finite value");
  }
  w.write(pose(3, 0, 0, 0, Eigen::Quaterniond::Identity()));
  w.close();
  EXPECT_EQ(read_tum(path).size(), 2U);
}

TEST(Tum, RandomBytesNeverCrash) {
  test::TempDir dir;
  const std::string path = dir.path("r.tum");
  std::mt19937_64 rng(77);
  int clean = 0, errors = 0;
  const std::string alphabet = "0123456789.-+e #\n\t nanif";
  for (int i = 0; i < 2000; ++i) {
    std::string text;
    const std::size_t n = rng() % 300;
    for (std::size_t k = 0; k < n; ++k) {
      text.push_back(i % 2 == 0 ? static_cast<char>(rng()) : alphabet[rng() % alphabet.size()]);
    }
    test::write_text(path, text);
    try {
      TumReader r(path);
      TumPose p;
      while (r.next(p)) ASSERT_TRUE(std::isfinite(p.t_s));
      ++clean;
    } catch (const IoError&) {
      ++errors;
    }
  }
  EXPECT_GT(clean, 50);
  EXPECT_GT(errors, 100);
}

// KITTI's odometry poses are a different format (3x4 matrices, 12 numbers a line): a clear error.
TEST(TumRealData, KittiPosesAreRejectedWithAReason) {
  ARMAP_REQUIRE_SHARED(path, "kitti00_pair/KITTI_00_gt.txt");
  EXPECT_NE(error_of(path).find(":1: expected 8 numbers 't x y z qx qy qz qw', found 12 fields"), std::string::npos);
}

}  // namespace
}  // namespace armap::io
