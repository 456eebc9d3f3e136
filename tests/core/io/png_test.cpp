// write_png: what it writes decodes to the same pixels (libpng's reader checks the signature, the
// chunk CRCs and the zlib stream), and every bad input or failed write is an IoError naming the file.
#include <png.h>

#include <cstdint>
#include <functional>
#include <filesystem>
#include <string>
#include <vector>

#include "armap/io/png.hpp"
#include "io_test_util.hpp"

namespace armap::io {
namespace {

using test::TempDir;

std::vector<std::uint8_t> gradient(int w, int h) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * w + x) * 3];
      p[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      p[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      p[2] = static_cast<std::uint8_t>((x * 7 + y * 13) % 256);
    }
  }
  return rgb;
}

// Decodes with libpng's simplified reader into 8-bit RGB; fails the test on a decode error.
std::vector<std::uint8_t> decode(const std::string& path, int& w, int& h) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_NE(png_image_begin_read_from_file(&image, path.c_str()), 0) << image.message;
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> out(PNG_IMAGE_SIZE(image));
  EXPECT_NE(png_image_finish_read(&image, nullptr, out.data(), 0, nullptr), 0) << image.message;
  w = static_cast<int>(image.width);
  h = static_cast<int>(image.height);
  return out;
}

std::string io_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  return "no IoError";
}

TEST(Png, RoundTripsEveryPixelAndStartsWithThePngSignature) {
  TempDir dir;
  const std::string path = dir.path("g.png");
  const std::vector<std::uint8_t> rgb = gradient(37, 23);  // odd sizes: no row padding assumed
  write_png(path, 37, 23, rgb);
  const std::vector<std::uint8_t> bytes = test::read_file(path);
  ASSERT_GE(bytes.size(), 33u);
  const std::vector<std::uint8_t> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + 8), signature);
  EXPECT_EQ(std::string(bytes.begin() + 12, bytes.begin() + 16), "IHDR");
  EXPECT_EQ(bytes[24], 8);  // bit depth
  EXPECT_EQ(bytes[25], 2);  // colour type RGB
  int w = 0, h = 0;
  EXPECT_EQ(decode(path, w, h), rgb);
  EXPECT_EQ(w, 37);
  EXPECT_EQ(h, 23);
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(Png, OverwritesAnOlderPicture) {
  TempDir dir;
  const std::string path = dir.path("g.png");
  write_png(path, 4, 4, gradient(4, 4));
  write_png(path, 2, 3, gradient(2, 3));
  int w = 0, h = 0;
  EXPECT_EQ(decode(path, w, h), gradient(2, 3));
}

TEST(Png, RefusesSizesThatDoNotMatchThePixels) {
  TempDir dir;
  const std::string path = dir.path("bad.png");
  EXPECT_EQ(io_error_of([&] { write_png(path, 4, 4, gradient(4, 3)); }),
            path + ": 36 bytes of pixels for a 4 x 4 RGB image (needs 48)");
  EXPECT_NE(io_error_of([&] { write_png(path, 0, 4, {}); }).find(path + ": cannot write a 0 x 4 PNG"), std::string::npos);
  EXPECT_NE(io_error_of([&] { write_png(path, -3, 4, {}); }).find("each side must be"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(Png, NamesTheFileWhenItCannotBeCreated) {
  TempDir dir;
  const std::string path = dir.path("no-such-folder/x.png");
  const std::string message = io_error_of([&] { write_png(path, 2, 2, gradient(2, 2)); });
  EXPECT_EQ(message.rfind(path + ".partial: cannot create: No such file or directory", 0), 0u) << message;
}

TEST(Png, AFullDiskIsAnErrorAndLeavesNoPicture) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  TempDir dir;
  // /dev/full accepts the open and fails every write with ENOSPC: a symlink makes it the .partial.
  const std::string path = dir.path("full.png");
  std::filesystem::create_symlink("/dev/full", path + ".partial");
  const std::string message = io_error_of([&] { write_png(path, 64, 64, gradient(64, 64)); });
  EXPECT_EQ(message.rfind(path + ".partial: ", 0), 0u) << message;
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace armap::io
