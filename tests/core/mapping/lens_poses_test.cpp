// The lens poses of the captures (core/mapping lens_poses): interpolated on SE(3) at the shutter,
// composed with each lens mount, the files matched by name, and the captures that cannot have a
// pose skipped with a reason.
#include "armap/mapping/lens_poses.hpp"
#include "armap/mapping/image_poses_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace armap::mapping {
namespace {

constexpr TstUs kT0 = 1'778'578'000'000'000;

config::CameraConfig four_lenses() {
  config::CameraConfig camera;
  for (int k = 0; k < 4; ++k) {
    config::LensConfig lens;
    lens.id = "cam" + std::to_string(k);
    lens.T_base_cam = Pose3d::from_xyz_rpy({0.0, 0.0, 0.55}, -M_PI / 2, 0.0, -M_PI / 2 + k * M_PI / 2);
    camera.lenses.push_back(lens);
  }
  return camera;
}

// A walk turning at 0.5 rad/s and moving 1 m/s along x, one pose every 0.1 s.
struct Walk {
  std::vector<TstUs> stamps;
  std::vector<Pose3d> poses;
  static Pose3d at(double t) { return Pose3d::from_xyz_rpy({t, 0.2 * t, 1.0}, 0.0, 0.0, 0.5 * t); }
  Walk() {
    for (int i = 0; i <= 100; ++i) {
      stamps.push_back(kT0 + i * 100'000);
      poses.push_back(at(0.1 * i));
    }
  }
};

TEST(LensPoses, InterpolatesAtTheShutterAndComposesEachMount) {
  const Walk w;
  const config::CameraConfig camera = four_lenses();
  CaptureEvent c;
  c.capture_id = 3;
  c.tst_us = kT0 + 2'350'000;  // between the sweeps at 2.3 and 2.4 s
  c.lens_mask = 0x0F;
  c.files = {"camera/3/lens0.jpg", "camera/3/lens1.jpg", "camera/3/lens3.jpg"};  // lens 2 failed
  const LensPoses r = lens_poses(w.stamps, w.poses, std::span(&c, 1), camera);
  ASSERT_EQ(r.poses.size(), 4u);
  EXPECT_TRUE(r.skipped.empty());
  for (int k = 0; k < 4; ++k) {
    const LensPose& p = r.poses[static_cast<std::size_t>(k)];
    EXPECT_EQ(p.capture_id, 3u);
    EXPECT_EQ(p.lens, k);
    EXPECT_EQ(p.lens_id, "cam" + std::to_string(k));
    // Linear between the two sweeps is exact for this walk's translation, slerp for its yaw.
    const Pose3d truth = Walk::at(2.35) * camera.lenses[static_cast<std::size_t>(k)].T_base_cam;
    EXPECT_LT((p.T_map_cam.translation() - truth.translation()).norm(), 1e-9);
    EXPECT_LT(rotation_angle_between(p.T_map_cam.rotation(), truth.rotation()), 1e-9);
  }
  EXPECT_EQ(r.poses[0].file, "camera/3/lens0.jpg");
  EXPECT_EQ(r.poses[2].file, "");  // by name, not by position
  EXPECT_EQ(r.poses[3].file, "camera/3/lens3.jpg");
}

TEST(LensPoses, ACaptureOnASweepStampTakesThatPose) {
  const Walk w;
  CaptureEvent c;
  c.tst_us = w.stamps[40];
  c.lens_mask = 0x01;
  const LensPoses r = lens_poses(w.stamps, w.poses, std::span(&c, 1), four_lenses());
  ASSERT_EQ(r.poses.size(), 1u);
  const Pose3d truth = w.poses[40] * four_lenses().lenses[0].T_base_cam;
  EXPECT_LT((r.poses[0].T_map_cam.translation() - truth.translation()).norm(), 1e-12);
}

TEST(LensPoses, CapturesWithoutAPoseAreSkippedWithAReason) {
  Walk w;
  // A 1 s hole in the trajectory (the odometry lost): sweeps 50..59 gone.
  w.stamps.erase(w.stamps.begin() + 50, w.stamps.begin() + 60);
  w.poses.erase(w.poses.begin() + 50, w.poses.begin() + 60);
  std::vector<CaptureEvent> captures(4);
  captures[0].capture_id = 0, captures[0].tst_us = kT0 - 1, captures[0].lens_mask = 0x0F;            // before the walk
  captures[1].capture_id = 1, captures[1].tst_us = kT0 + 5'500'000, captures[1].lens_mask = 0x0F;    // in the hole
  captures[2].capture_id = 2, captures[2].tst_us = kT0 + 20'000'000, captures[2].lens_mask = 0x0F;   // after it
  captures[3].capture_id = 3, captures[3].tst_us = kT0 + 1'000'000, captures[3].lens_mask = 0x30;    // no such lenses
  const LensPoses r = lens_poses(w.stamps, w.poses, captures, four_lenses());
  EXPECT_TRUE(r.poses.empty());
  ASSERT_EQ(r.skipped.size(), 5u);
  EXPECT_NE(r.skipped[0].find("outside the trajectory's time span"), std::string::npos) << r.skipped[0];
  EXPECT_NE(r.skipped[1].find("apart"), std::string::npos) << r.skipped[1];
  EXPECT_NE(r.skipped[2].find("outside"), std::string::npos) << r.skipped[2];
  EXPECT_NE(r.skipped[3].find("lens bit 4 has no lens"), std::string::npos) << r.skipped[3];
  EXPECT_THROW(lens_poses(w.stamps, std::span(w.poses).first(3), captures, four_lenses()), std::invalid_argument);
  EXPECT_EQ(lens_poses({}, {}, captures, four_lenses()).skipped.size(), 4u);
}

TEST(ImagePosesFile, ReadsBackWhatItWritesAndRefusesBadDocuments) {
  const Walk w;
  CaptureEvent c;
  c.capture_id = 7;
  c.tst_us = kT0 + 1'234'567;
  c.lens_mask = 0x05;
  c.files = {"camera/7/lens0.jpg", "camera/7/lens2.jpg"};
  const LensPoses poses = lens_poses(w.stamps, w.poses, std::span(&c, 1), four_lenses());
  const nlohmann::json doc = image_poses_document(poses);
  const std::vector<LensPose> back = parse_image_poses(nlohmann::json::parse(doc.dump()), "p.json");
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].capture_id, 7u);
    EXPECT_EQ(back[i].lens, poses.poses[i].lens);
    EXPECT_EQ(back[i].lens_id, poses.poses[i].lens_id);
    EXPECT_EQ(back[i].tst_us, c.tst_us);
    EXPECT_EQ(back[i].file, poses.poses[i].file);
    EXPECT_LT((back[i].T_map_cam.translation() - poses.poses[i].T_map_cam.translation()).norm(), 1e-12);
  }
  auto refuses = [](nlohmann::json bad, const std::string& expected) {
    try {
      parse_image_poses(bad, "p.json");
      ADD_FAILURE() << "accepted " << bad.dump();
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  nlohmann::json bad = doc;
  bad["format"] = "other";
  refuses(bad, "not an armap-image-poses document");
  bad = doc;
  bad["version"] = 2;
  refuses(bad, "version 2");
  bad = doc;
  bad["images"][1].erase("T_map_cam");
  refuses(bad, "images[1]: no \"T_map_cam\"");
  bad = doc;
  bad["images"][0]["T_map_cam"]["q"] = {0.0, 0.0, 0.0, 2.0};
  refuses(bad, "not a unit quaternion");
  bad = doc;
  bad["images"][0]["T_map_cam"]["t"] = {0.0, "x", 0.0};
  refuses(bad, "expected a number");
  bad = doc;
  bad["images"][0]["capture_id"] = -1;
  refuses(bad, "must be integers");
}

}  // namespace
}  // namespace armap::mapping
