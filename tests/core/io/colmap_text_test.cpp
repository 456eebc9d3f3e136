// The COLMAP text model: what write_colmap_text writes reads back (cameras, world-to-camera poses,
// names), in COLMAP's layout (two lines an image, w first), and bad names or lines are refused.
#include "armap/io/colmap_text.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "armap/io/io_error.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::io {
namespace {

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ColmapText, WritesAModelThatReadsBack) {
  const armap::test::ScratchDir dir("colmap_text");
  const std::vector<ColmapCamera> cameras = {{1, "OPENCV_FISHEYE", 2304, 3840, {930, 930, 1152, 1920, 0.02, -0.01, 0.003, -0.0005}},
                                             {2, "OPENCV_FISHEYE", 2304, 3840, {931, 929, 1150, 1921, 0.0, 0.0, 0.0, 0.0}}};
  std::vector<ColmapImage> images;
  for (std::uint32_t i = 1; i <= 3; ++i) {
    images.push_back({i, Pose3d::from_xyz_rpy({0.1 * i, -0.2, 1.5}, 0.1, -0.2, 0.3 * i), 1 + i % 2,
                      std::to_string(i) + "/lens0.jpg"});
  }
  const std::vector<Eigen::Vector3f> points = {{1, 2, 3}, {-1.5f, 0.25f, 2}};
  write_colmap_text(dir.path("model"), cameras, images, points);
  const auto c = read_colmap_cameras(dir.path("model/cameras.txt"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].model, "OPENCV_FISHEYE");
  EXPECT_EQ(c[0].width, 2304);
  EXPECT_EQ(c[0].params, cameras[0].params);
  const auto m = read_colmap_images(dir.path("model/images.txt"));
  ASSERT_EQ(m.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(m[i].id, images[i].id);
    EXPECT_EQ(m[i].camera_id, images[i].camera_id);
    EXPECT_EQ(m[i].name, images[i].name);
    EXPECT_LT((m[i].T_cam_world.translation() - images[i].T_cam_world.translation()).norm(), 1e-12);
    EXPECT_LT(rotation_angle_between(m[i].T_cam_world.rotation(), images[i].T_cam_world.rotation()), 1e-9);
  }
  // COLMAP's layout: w first, and an (empty) 2D points line after each image.
  const std::string im = text_of(dir.path("model/images.txt"));
  const Eigen::Quaterniond q = images[0].T_cam_world.rotation();
  std::ostringstream first;
  first << "\n1 " << q.w();
  EXPECT_NE(im.find(first.str().substr(0, 6)), std::string::npos) << im;
  EXPECT_NE(im.find("1/lens0.jpg\n\n2 "), std::string::npos) << im;
  const std::string p = text_of(dir.path("model/points3D.txt"));
  EXPECT_NE(p.find("\n1 1.0000 2.0000 3.0000 128 128 128 0\n2 -1.5000 0.2500 2.0000 128 128 128 0\n"), std::string::npos) << p;
}

TEST(ColmapText, RefusesWhatCOLMAPCouldNotRead) {
  const armap::test::ScratchDir dir("colmap_text_bad");
  const std::vector<ColmapCamera> cameras = {{1, "OPENCV_FISHEYE", 10, 10, {1, 1, 5, 5, 0, 0, 0, 0}}};
  std::vector<ColmapImage> images = {{1, Pose3d{}, 1, "a b.jpg"}};
  EXPECT_THROW(write_colmap_text(dir.path("m"), cameras, images, {}), std::invalid_argument);
  images[0] = {1, Pose3d{}, 7, "a.jpg"};
  EXPECT_THROW(write_colmap_text(dir.path("m"), cameras, images, {}), std::invalid_argument);
  std::filesystem::create_directories(dir.path("m"));
  std::ofstream(dir.path("m/images.txt")) << "# c\n1 1 0 0 0 0 0 0 1\n\n";  // no name
  try {
    read_colmap_images(dir.path("m/images.txt"));
    ADD_FAILURE() << "accepted a short line";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("images.txt:2"), std::string::npos) << e.what();
  }
  std::ofstream(dir.path("m/images.txt")) << "1 2 0 0 0 0 0 0 1 a.jpg\n\n";
  EXPECT_THROW(read_colmap_images(dir.path("m/images.txt")), IoError);  // not a unit quaternion
  std::ofstream(dir.path("m/cameras.txt")) << "1 OPENCV_FISHEYE 10 x 1 1 5 5\n";
  EXPECT_THROW(read_colmap_cameras(dir.path("m/cameras.txt")), IoError);
}

}  // namespace
}  // namespace armap::io
