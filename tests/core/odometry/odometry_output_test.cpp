// The odometry's output folder: what each file holds after a run, the completion mark (the
// trajectory is .partial until finish), stale outputs of an earlier run, the decimated map, and
// write failures (/dev/full, a full tmpfs) reported as IoErrors.
#include <sched.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <set>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "armap/io/durable_file.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/pcd.hpp"
#include "armap/io/ply.hpp"
#include "armap/io/tum.hpp"
#include "armap/odometry/odometry_output.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/run_command.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::odometry {
namespace {

namespace fs = std::filesystem;

constexpr TstUs kT0 = 1'778'578'000'000'000;

// Sweep k: the base 0.5 m further along x, a 2 x 2 m wall of points 3 m ahead at 1 cm spacing,
// times spread over the 0.1 s sweep.
OdometryResult sweep(int k) {
  OdometryResult r;
  r.stamp_tst_us = kT0 + k * 100'000 + 3;
  r.T_map_base = Pose3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.5 * k, 0, 0));
  r.health = k == 2 ? Health::kLost : Health::kTracking;
  r.flags = k == 1 ? std::uint32_t{kFlagDegenerate} : 0u;
  r.deskewed.stamp_tst_us = r.stamp_tst_us;
  r.deskewed.frame = ScanFrame::kBase;
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 200; ++j) {
      LidarPoint p;
      p.x = 3.0f - 0.5f * static_cast<float>(k);  // the same wall in the map frame
      p.y = -1.0f + 0.01f * static_cast<float>(i);
      p.z = 0.01f * static_cast<float>(j);
      p.intensity = static_cast<float>(k + 1);
      p.ring = static_cast<std::uint16_t>(j % 16);
      p.lidar_id = static_cast<std::uint8_t>(i % 2);
      p.dt_ns = (i * 200 + j) * 2'500 - 50'000'000;
      r.deskewed.points.push_back(p);
    }
  }
  return r;
}

TEST(OdometryOutput, FinishedRunHasEveryFile) {
  armap::test::ScratchDir tmp("odom_output");
  const std::string dir = tmp.path("run");
  OutputOptions options;
  options.map.voxel_m = 0.2;
  OdometryOutputWriter w(dir, options);
  for (int k = 0; k < 4; ++k) w.write(sweep(k));
  // During the run the trajectory is partial and nothing says "complete".
  EXPECT_TRUE(fs::exists(dir + "/trajectory.tum.partial"));
  EXPECT_FALSE(fs::exists(dir + "/trajectory.tum"));
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  EXPECT_EQ(io::read_tum(dir + "/trajectory.tum.partial").size(), 4U);  // flushed per sweep

  RunInfo info;
  info.input = "bundle-x";
  info.timing.p50_ms = 12.5;
  w.finish(info);
  EXPECT_FALSE(fs::exists(dir + "/trajectory.tum.partial"));
  const auto poses = io::read_tum(dir + "/trajectory.tum");
  ASSERT_EQ(poses.size(), 4U);
  EXPECT_EQ(seconds_to_tst(poses[3].t_s), kT0 + 300'003);
  EXPECT_NE(armap::test::read_text(dir + "/trajectory.tum").find("\n1778578000.300003 1.5 0 0 0 0 0 1\n"),
            std::string::npos);

  const nlohmann::json s = nlohmann::json::parse(armap::test::read_text(dir + "/summary.json"));
  EXPECT_EQ(s["complete"], true);
  EXPECT_EQ(s["bundle"], "bundle-x");
  EXPECT_EQ(s["sweeps"], 4);
  EXPECT_EQ(s["health"]["tracking"], 3);
  EXPECT_EQ(s["health"]["lost"], 1);
  EXPECT_EQ(s["flags"]["degenerate"], 1);
  EXPECT_DOUBLE_EQ(s["duration_s"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(s["path_m"].get<double>(), 1.5);
  EXPECT_EQ(s["time_ms"]["p50"], 12.5);
  EXPECT_EQ(s["map"]["voxel_m"], 0.2);
  EXPECT_EQ(s["map"]["points"], 3 * 40'000);  // the lost sweep is left out of the map

  std::ifstream lines(dir + "/sweeps.jsonl");
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) EXPECT_EQ(nlohmann::json::parse(line)["sweep"], n);
  EXPECT_EQ(n, 4);

  const io::PointCloud scan = io::read_pcd(dir + "/scans/000001.pcd");
  ASSERT_EQ(scan.size(), 40'000U);
  EXPECT_EQ(scan.stamp_tst_us, kT0 + 100'003);
  EXPECT_EQ(scan.time_s.front(), static_cast<double>(-0.05f));
  EXPECT_EQ(scan.ring[200], 16);  // ring 0 of lidar 1 follows lidar 0's 16 rings

  // The wall 3 m ahead in the map frame, every sweep on the same voxels: 10 x 10 voxels of 0.2 m
  // (each holding about 20 x 20 points), at the mean of their points, first seen at t = 0.
  const io::PointCloud map = io::read_ply(dir + "/map.ply");
  ASSERT_EQ(map.size(), 100U);
  EXPECT_EQ(map.stamp_tst_us, kT0 + 3);
  for (std::size_t i = 0; i < map.size(); ++i) {
    EXPECT_NEAR(map.points[i].x(), 3.0f, 1e-5f);
    // the mean of a voxel's points lies inside it, well away from its faces
    const float cell_y = std::fmod(map.points[i].y() + 1.0f, 0.2f);
    EXPECT_TRUE(cell_y > 0.08f && cell_y < 0.12f) << map.points[i].transpose();
    EXPECT_TRUE(map.points[i].z() > 0.0f && map.points[i].z() < 2.0f) << map.points[i].transpose();
    EXPECT_NEAR(map.intensity[i], (1.0f + 2.0f + 4.0f) / 3.0f, 1e-5f);
    EXPECT_EQ(map.time_s[i], 0.0);
  }
}

TEST(OdometryOutput, UnfinishedRunLeavesOnlyThePartialTrajectory) {
  armap::test::ScratchDir tmp("odom_output");
  const std::string dir = tmp.path("run");
  {
    OdometryOutputWriter w(dir);
    w.write(sweep(0));
    w.write(sweep(1));
  }  // destroyed without finish(): what an exception mid-run leaves
  EXPECT_EQ(io::read_tum(dir + "/trajectory.tum.partial").size(), 2U);
  EXPECT_FALSE(fs::exists(dir + "/trajectory.tum"));
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  EXPECT_FALSE(fs::exists(dir + "/map.ply"));
}

TEST(OdometryOutput, AnEarlierRunsOutputsAreRemoved) {
  armap::test::ScratchDir tmp("odom_output");
  const std::string dir = tmp.path("run");
  {
    OdometryOutputWriter w(dir);
    for (int k = 0; k < 3; ++k) w.write(sweep(k));
    w.finish({});
  }
  ASSERT_TRUE(fs::exists(dir + "/scans/000002.pcd"));
  OutputOptions no_scans;
  no_scans.write_scans = false;
  no_scans.write_map = false;
  OdometryOutputWriter again(dir, no_scans);
  // A stale trajectory.tum would pass this run off as complete; stale scans would be mapped with
  // this run's poses.
  EXPECT_FALSE(fs::exists(dir + "/trajectory.tum"));
  EXPECT_FALSE(fs::exists(dir + "/summary.json"));
  EXPECT_FALSE(fs::exists(dir + "/map.ply"));
  EXPECT_FALSE(fs::exists(dir + "/scans"));
  again.write(sweep(0));
  again.finish({});
  EXPECT_TRUE(nlohmann::json::parse(armap::test::read_text(dir + "/summary.json"))["map"].is_null());
}

// At the voxel limit the grid coarsens (spacing x 2, blocks of 8 merged) instead of dropping what
// comes next: the 2 x 2 m wall at 1 cm needs 40,000 voxels, so a 1000-voxel map ends at 8 cm
// (625 voxels), every point kept, each voxel at the mean of its points.
TEST(OdometryOutput, DecimatedMapIsBoundedAndRefusesBadSpacing) {
  DecimatedMapParams p;
  p.voxel_m = 0.01;
  p.max_voxels = 1000;
  DecimatedMap map(p);
  map.add(sweep(0).deskewed, Pose3d());
  EXPECT_EQ(map.coarsenings(), 3);
  EXPECT_DOUBLE_EQ(map.voxel_m(), 0.08);
  EXPECT_LE(map.voxels(), 1000U);
  EXPECT_GE(map.voxels(), 600U);
  EXPECT_EQ(map.points_added(), 40'000U);
  EXPECT_EQ(map.points_dropped(), 0U);
  const io::PointCloud c = map.cloud();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& q : c.points) {
    EXPECT_NEAR(q.x(), 3.0f, 1e-4f);
    EXPECT_TRUE(q.y() >= -1.0f && q.y() <= 1.0f && q.z() >= 0.0f && q.z() <= 2.0f) << q.transpose();
    sum += q.cast<double>();
  }
  // Every voxel of this grid holds the same number of points (10 x 10 of the 8 cm blocks hold 8 x 8,
  // the wall's edges fewer), so the plain mean of the voxels is near the wall's middle.
  EXPECT_NEAR(sum.y() / static_cast<double>(c.size()), -0.005, 0.03);
  Scan far;
  LidarPoint p_far;
  p_far.x = 1e5f;  // beyond the ±2^20 voxels of 8 cm
  far.points = {p_far};
  map.add(far, Pose3d());
  EXPECT_EQ(map.points_dropped(), 1U);
  EXPECT_THROW(DecimatedMap(DecimatedMapParams{0.0, 10}), std::invalid_argument);
  EXPECT_THROW(DecimatedMap(DecimatedMapParams{std::nan(""), 10}), std::invalid_argument);
  EXPECT_THROW(DecimatedMap(DecimatedMapParams{0.1, 0}), std::invalid_argument);
  EXPECT_EQ(DecimatedMap().cloud().size(), 0U);
}

TEST(OdometryOutput, WriteToAFullDeviceIsAnIoError) {
  // /dev/full accepts the open and fails every write with ENOSPC, the way a full disk does.
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "/dev/full not present";
  try {
    io::FileHandle f("/dev/full", io::FileHandle::Mode::kCreate);
    const std::string text(1 << 16, 'x');  // beyond stdio's buffer, so write() itself reaches the device
    f.write(text.data(), text.size());
    f.sync();
    FAIL() << "no IoError";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

// The whole run on a tmpfs too small for it, at sizes one page apart, so the disk fills at a
// different file each time (trajectory, sweeps.jsonl, map.ply, summary.json), and once with the
// scans: whichever write hits the full disk throws an IoError saying so, and trajectory.tum, the
// mark of a complete run, never appears. The mounts live in this process's own mount namespace
// and vanish with it, even if the test dies.
TEST(OdometryOutput, FullDiskAtAnyPointIsReportedAndLeavesTheRunIncomplete) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a tmpfs needs root";
  if (::unshare(CLONE_NEWNS) != 0 || ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) {
    GTEST_SKIP() << "no private mount namespace here: " << std::strerror(errno);
  }
  armap::test::ScratchDir tmp("odom_full");
  const std::string mnt = tmp.path("tmpfs");
  fs::create_directories(mnt);
  int failed = 0, completed = 0;
  std::set<std::string> failing_files;
  const auto attempt = [&](int kib, bool scans) {
    ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", 0, ("size=" + std::to_string(kib) + "k").c_str()), 0)
        << std::strerror(errno);
    const std::string dir = mnt + "/run";
    std::string error;
    try {
      OutputOptions options;
      options.write_scans = scans;
      options.map.voxel_m = 0.05;
      OdometryOutputWriter w(dir, options);
      for (int k = 0; k < 6; ++k) w.write(sweep(k));
      w.finish({});
    } catch (const io::IoError& e) {
      error = e.what();
    }
    if (error.empty()) {
      ++completed;
      EXPECT_EQ(io::read_tum(dir + "/trajectory.tum").size(), 6U) << kib;
      EXPECT_TRUE(fs::exists(dir + "/summary.json")) << kib;
    } else {
      ++failed;
      failing_files.insert(fs::path(error.substr(0, error.find(':'))).filename().string());
      EXPECT_NE(error.find("No space left on device"), std::string::npos) << kib << " KiB: " << error;
      EXPECT_FALSE(fs::exists(dir + "/trajectory.tum")) << kib << " KiB: " << error;
    }
    ASSERT_EQ(::umount(mnt.c_str()), 0) << std::strerror(errno);
  };
  for (int kib = 4; kib <= 48; kib += 4) attempt(kib, false);
  attempt(1024, true);   // the scans alone need 6 x 720 kB
  attempt(16384, true);
  EXPECT_GE(failed, 4);
  EXPECT_GE(completed, 2);
  // The disk filled at the summary and at the map as well as at the per-sweep files.
  EXPECT_TRUE(failing_files.count("summary.json.tmp")) << ::testing::PrintToString(failing_files);
  EXPECT_TRUE(failing_files.count("map.ply")) << ::testing::PrintToString(failing_files);
  EXPECT_TRUE(failing_files.count("sweeps.jsonl")) << ::testing::PrintToString(failing_files);
}

}  // namespace
}  // namespace armap::odometry
