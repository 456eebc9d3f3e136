// The bundle-directory camera: JPEG and PNG lens files, and every way a lens image can be bad.
#include "armap/camera/directory_camera_backend.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "camera_test_util.hpp"

namespace armap::camera {
namespace {

using test::fake_jpeg;
using test::TempDir;
using test::write_file;

std::vector<std::uint8_t> fake_png() {
  return {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
}

// Polls until nothing is pending; returns how many polls it took.
int drain(DirectoryCameraBackend& b, LensFetch& f) {
  int polls = 0;
  while (f.pending() && polls < 100) {
    b.poll(f, 1000 + polls);
    ++polls;
  }
  return polls;
}

TEST(ImageFormat, SniffedFromTheFirstBytes) {
  EXPECT_EQ(sniff_image_format(fake_jpeg(1, 0)), ImageFormat::kJpeg);
  EXPECT_EQ(sniff_image_format(fake_png()), ImageFormat::kPng);
  const std::vector<std::uint8_t> soi_only = {0xFF, 0xD8};
  EXPECT_EQ(sniff_image_format(soi_only), ImageFormat::kUnknown);
  EXPECT_EQ(sniff_image_format({}), ImageFormat::kUnknown);
  EXPECT_EQ(lens_image_path(12, 3, ImageFormat::kPng), "camera/12/lens3.png");
}

TEST(DirectoryCameraBackend, ServesEachLensOnePerPoll) {
  TempDir dir;
  for (int k = 0; k < 4; ++k) write_file(dir.path("camera/7/lens" + std::to_string(k) + ".jpg"), fake_jpeg(7, k));
  DirectoryCameraBackend b(dir.path());
  LensFetch f;
  b.begin(7, 0x0F, 0, f);
  EXPECT_TRUE(f.pending());
  EXPECT_EQ(drain(b, f), 4) << "one lens file per poll keeps every call short";
  for (int k = 0; k < 4; ++k) {
    const LensSlot& s = f.lenses[static_cast<std::size_t>(k)];
    ASSERT_EQ(s.state, LensState::kDone) << s.why;
    EXPECT_EQ(s.image.bytes, fake_jpeg(7, k));
    EXPECT_EQ(s.image.format, ImageFormat::kJpeg);
  }
}

TEST(DirectoryCameraBackend, PngAndPartialMasks) {
  TempDir dir;
  write_file(dir.path("camera/3/lens1.png"), fake_png());
  write_file(dir.path("camera/3/lens0.jpg"), fake_jpeg(3, 0));
  DirectoryCameraBackend b(dir.path());
  LensFetch f;
  b.begin(3, 0x02, 0, f);
  drain(b, f);
  EXPECT_EQ(f.lenses[0].state, LensState::kNotRequested);
  ASSERT_EQ(f.lenses[1].state, LensState::kDone) << f.lenses[1].why;
  EXPECT_EQ(f.lenses[1].image.format, ImageFormat::kPng);
}

TEST(DirectoryCameraBackend, BadLensImagesFailWithTheFileNamed) {
  TempDir dir;
  write_file(dir.path("camera/9/lens0.jpg"), fake_jpeg(9, 0));
  write_file(dir.path("camera/9/lens1.jpg"), {});
  write_file(dir.path("camera/9/lens2.jpg"), fake_png());               // a PNG under a .jpg name
  std::filesystem::create_directories(dir.path("camera/9/lens3.jpg"));  // a directory, not a file
  DirectoryCameraBackend b(dir.path());
  LensFetch f;
  b.begin(9, 0x0F, 0, f);
  drain(b, f);
  EXPECT_EQ(f.lenses[0].state, LensState::kDone);
  EXPECT_EQ(f.lenses[1].state, LensState::kFailed);
  EXPECT_EQ(f.lenses[1].why, "camera/9/lens1.jpg: empty file");
  EXPECT_EQ(f.lenses[2].why, "camera/9/lens2.jpg: not a JPEG (first bytes)");
  EXPECT_TRUE(f.lenses[2].image.bytes.empty()) << "a refused image must not be passed on";
  EXPECT_EQ(f.lenses[3].why, "no image: neither camera/9/lens3.jpg nor camera/9/lens3.png exists");
}

TEST(DirectoryCameraBackend, MissingCaptureFolderFailsEveryLens) {
  TempDir dir;
  DirectoryCameraBackend b(dir.path());
  LensFetch f;
  b.begin(40, 0x0F, 0, f);
  drain(b, f);
  for (const LensSlot& s : f.lenses) EXPECT_EQ(s.state, LensState::kFailed);
  EXPECT_EQ(f.lenses[2].why, "no image: neither camera/40/lens2.jpg nor camera/40/lens2.png exists");
}

TEST(DirectoryCameraBackend, CancelStopsWork) {
  TempDir dir;
  write_file(dir.path("camera/1/lens0.jpg"), fake_jpeg(1, 0));
  DirectoryCameraBackend b(dir.path());
  LensFetch f;
  b.begin(1, 0x01, 0, f);
  b.cancel();
  b.poll(f, 0);
  EXPECT_EQ(f.lenses[0].state, LensState::kPending);
  std::string why;
  EXPECT_FALSE(b.recover(&why));
  EXPECT_EQ(why, "directory backend has no way to reset the camera");
}

TEST(DirectoryCameraBackend, RootMustBeADirectory) {
  TempDir dir;
  EXPECT_THROW(DirectoryCameraBackend(dir.path("absent")), std::invalid_argument);
}

}  // namespace
}  // namespace armap::camera
