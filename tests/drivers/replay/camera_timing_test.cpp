// The replayer's camera role: the daemon's capture id from the trigger's low byte, "µs since the
// last PPS" from the replay clock, and the images staged for each trigger.
#include "armap/replay/camera_timing.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "armap/replay/capture_stager.hpp"
#include "armap/test/file_bytes.hpp"
#include "armap/test/scratch_dir.hpp"

namespace armap::replay {
namespace {

namespace fs = std::filesystem;
using std::chrono::microseconds;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

TEST(CaptureIdUnwrapper, TheDaemonsIdsFromOneAreUnwrappedPastTheByte) {
  CaptureIdUnwrapper ids;
  for (std::uint32_t id = 1; id <= 600; ++id) {
    EXPECT_EQ(ids.full_id(static_cast<std::uint8_t>(id & 0xFF)), id) << id;
  }
}

TEST(CaptureIdUnwrapper, TheSameCaptureTriggeredAgainKeepsItsIdAndSkippedIdsCountForward) {
  CaptureIdUnwrapper ids;
  EXPECT_EQ(ids.full_id(1), 1u);
  EXPECT_EQ(ids.full_id(1), 1u);  // a repeated trigger of capture 1
  EXPECT_EQ(ids.full_id(5), 5u);  // captures 2..4 refused or lost before the trigger
  EXPECT_EQ(ids.full_id(250), 250u);
  EXPECT_EQ(ids.full_id(3), 259u);  // across the wrap
}

TEST(UsSincePps, IsTheWallTimeSinceThePpsTimesTheSpeedInTheRigsRange) {
  EXPECT_EQ(us_since_pps(microseconds(250'000), 1.0), 250'000u);
  EXPECT_EQ(us_since_pps(microseconds(250'000), 4.0), 999'999u);  // a whole second at 4x: clamped
  EXPECT_EQ(us_since_pps(microseconds(100'000), 4.0), 400'000u);
  EXPECT_EQ(us_since_pps(nanoseconds(1'999), 0.5), 0u);          // floored to whole µs
  EXPECT_EQ(us_since_pps(nanoseconds(123'456'789), 2.0), 246'913u);
  EXPECT_EQ(us_since_pps(milliseconds(5000), 1.0), 999'999u);    // the bundle's PPS stopped: still a valid frame
  EXPECT_EQ(us_since_pps(microseconds(-20), 1.0), 0u);           // the PPS is due just after "now"
}

CaptureEvent capture(std::uint32_t id, CaptureStatus status, std::vector<std::string> files) {
  CaptureEvent e;
  e.capture_id = id;
  e.status = status;
  e.lens_mask = 0x0F;
  e.files = std::move(files);
  return e;
}

TEST(CaptureStager, StagesTheNextRecordedCaptureUnderTheDaemonsIdAndCycles) {
  const test::ScratchDir dir("armap_stager");
  const std::string bundle = dir.path("bundle"), stage = dir.path("stage");
  test::write_text(bundle + "/camera/7/lens0.jpg", "\xFF\xD8\xFF seven-0");
  test::write_text(bundle + "/camera/7/lens2.jpg", "\xFF\xD8\xFF seven-2");
  test::write_text(bundle + "/camera/9/lens1.png", "\x89PNG nine-1");
  CaptureStager stager(bundle,
                       {capture(7, CaptureStatus::kOk, {"camera/7/lens0.jpg", "camera/7/lens2.jpg"}),
                        capture(8, CaptureStatus::kNoImages, {}),
                        capture(9, CaptureStatus::kLensFailed, {"camera/9/lens1.png", "camera/9/lens3.jpg"})},
                       stage);
  const StagedCapture first = stager.stage(1);
  EXPECT_EQ(first.recorded_id, 7u);
  EXPECT_EQ(first.images, 2u);
  EXPECT_EQ(test::read_text(stage + "/camera/1/lens0.jpg"), "\xFF\xD8\xFF seven-0");
  EXPECT_EQ(test::read_text(stage + "/camera/1/lens2.jpg"), "\xFF\xD8\xFF seven-2");
  EXPECT_FALSE(fs::exists(stage + "/camera/1/lens1.jpg"));
  for (const auto& e : fs::directory_iterator(stage + "/camera/1")) {
    EXPECT_EQ(e.path().extension(), ".jpg") << "no partial file left behind: " << e.path();
  }

  const StagedCapture second = stager.stage(2);  // no_images: nothing to stage, the daemon's lenses fail
  EXPECT_EQ(second.recorded_id, 8u);
  EXPECT_EQ(second.images, 0u);
  EXPECT_FALSE(fs::exists(stage + "/camera/2"));

  const StagedCapture third = stager.stage(3);  // lens_failed: the lenses it has, and what the bundle lacks
  EXPECT_EQ(third.images, 1u);
  EXPECT_EQ(test::read_text(stage + "/camera/3/lens1.png"), "\x89PNG nine-1");
  ASSERT_EQ(third.missing.size(), 1u);
  EXPECT_EQ(third.missing[0], "camera/9/lens3.jpg");

  const StagedCapture fourth = stager.stage(4);  // more captures than the bundle: it starts over
  EXPECT_EQ(fourth.recorded_id, 7u);
  EXPECT_EQ(test::read_text(stage + "/camera/4/lens2.jpg"), "\xFF\xD8\xFF seven-2");
  EXPECT_EQ(stager.images_staged(), 5u);
}

TEST(CaptureStager, WithoutCapturesOrAStagingFolderNothingIsStaged) {
  const test::ScratchDir dir("armap_stager");
  test::write_text(dir.path("b/camera/1/lens0.jpg"), "\xFF\xD8\xFF");
  CaptureStager none(dir.path("b"), {}, dir.path("stage"));
  EXPECT_FALSE(none.stage(1).recorded_id.has_value());
  CaptureStager v4l2_rig(dir.path("b"), {capture(1, CaptureStatus::kOk, {"camera/1/lens0.jpg"})}, "");
  EXPECT_FALSE(v4l2_rig.can_stage());
  const StagedCapture s = v4l2_rig.stage(1);
  EXPECT_EQ(s.recorded_id, 1u);
  EXPECT_EQ(s.images, 0u);
  EXPECT_FALSE(fs::exists(dir.path("stage")));
}

TEST(CaptureStager, LensIndicesComeFromTheFileNames) {
  EXPECT_EQ(lens_of_image_path("camera/3/lens2.jpg"), 2);
  EXPECT_EQ(lens_of_image_path("camera/3/lens0.png"), 0);
  EXPECT_EQ(lens_of_image_path("camera/3/lens4.jpg"), -1);
  EXPECT_EQ(lens_of_image_path("camera/3/lens12.jpg"), -1);
  EXPECT_EQ(lens_of_image_path("camera/3/cam0.jpg"), -1);
}

}  // namespace
}  // namespace armap::replay
