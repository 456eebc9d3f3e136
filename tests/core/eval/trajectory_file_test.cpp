// Loading trajectories for evaluation: armap_io's TUM errors ("file:line") pass through, and
// empty or time-disordered files are refused with the file's name.
#include <string>

#include <gtest/gtest.h>

#include "armap/eval/trajectory.hpp"
#include "armap/io/io_error.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::eval {
namespace {

std::string error_of(const std::string& path) {
  try {
    load_tum_trajectory(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(LoadTumTrajectory, ReadsPosesInOrder) {
  armap::test::ScratchDir dir("eval_traj");
  armap::test::write_text(dir.path("a.tum"), "# t x y z qx qy qz qw\n1.5 1 2 3 0 0 0 1\n2.5 4 5 6 0 0 1 0\n");
  const auto poses = load_tum_trajectory(dir.path("a.tum"));
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[1].t_s, 2.5);
  EXPECT_EQ(poses[1].pose.translation(), Eigen::Vector3d(4, 5, 6));
}

TEST(LoadTumTrajectory, BadFilesAreErrorsNamingFileAndLine) {
  armap::test::ScratchDir dir("eval_traj");
  armap::test::write_text(dir.path("empty.tum"), "");
  armap::test::write_text(dir.path("header.tum"), "# t x y z qx qy qz qw\n");
  armap::test::write_text(dir.path("nan.tum"), "# header\n1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n");
  armap::test::write_text(dir.path("short.tum"), "1 0 0 0 0 0 0 1\n2 0 0\n3 0 0 0 0 0 0 1\n");
  armap::test::write_text(dir.path("back.tum"), "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n1.5 0 0 0 0 0 0 1\n");

  EXPECT_NE(error_of(dir.path("empty.tum")).find("empty.tum: no poses"), std::string::npos);
  EXPECT_NE(error_of(dir.path("header.tum")).find("no poses"), std::string::npos);
  EXPECT_NE(error_of(dir.path("nan.tum")).find("nan.tum:3"), std::string::npos) << error_of(dir.path("nan.tum"));
  EXPECT_NE(error_of(dir.path("short.tum")).find("short.tum:2"), std::string::npos) << error_of(dir.path("short.tum"));
  const std::string back = error_of(dir.path("back.tum"));
  EXPECT_NE(back.find("back.tum: pose 3"), std::string::npos) << back;
  EXPECT_THROW(load_tum_trajectory(dir.path("missing.tum")), armap::io::IoError);
}

}  // namespace
}  // namespace armap::eval
