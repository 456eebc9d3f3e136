// write_png, write_png_gray16: what they write decodes to the same pixels (libpng's reader checks the
// signature, the chunk CRCs and the zlib stream), 16-bit samples are big-endian in the file, and every
// bad input or failed write is an IoError naming the file; read_png_gray16 reads them back and
// refuses anything else, cut or corrupt files included.
#include <png.h>
#include <zlib.h>

#include <cstdint>
#include <functional>
#include <filesystem>
#include <random>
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


std::vector<std::uint16_t> depth_ramp(int w, int h) {
  std::vector<std::uint16_t> v(static_cast<std::size_t>(w) * h);
  std::mt19937 rng(7);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::uint16_t>(rng());
  v[0] = 0;
  v[1] = 0xFFFF;
  v[2] = 0x0102;  // high byte 01, low byte 02: the order in the file shows
  return v;
}

// The samples of a 16-bit gray PNG as libpng's low-level reader gives them without any
// transformation: two bytes per sample in the order the file holds them.
std::vector<std::uint8_t> raw_rows(const std::string& path, int& w, int& h, int& depth, int& type) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  EXPECT_NE(f, nullptr);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_read_info(png, info);
  w = static_cast<int>(png_get_image_width(png, info));
  h = static_cast<int>(png_get_image_height(png, info));
  depth = png_get_bit_depth(png, info);
  type = png_get_color_type(png, info);
  const std::size_t stride = png_get_rowbytes(png, info);
  std::vector<std::uint8_t> bytes(stride * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) png_read_row(png, bytes.data() + stride * static_cast<std::size_t>(y), nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return bytes;
}

TEST(PngGray16, StoresSamplesBigEndianAndLibpngReadsThemBack) {
  TempDir dir;
  const std::string path = dir.path("d.png");
  const std::vector<std::uint16_t> v = depth_ramp(41, 17);
  write_png_gray16(path, 41, 17, v, 1);
  const std::vector<std::uint8_t> bytes = test::read_file(path);
  ASSERT_GE(bytes.size(), 33u);
  EXPECT_EQ(bytes[24], 16);  // bit depth
  EXPECT_EQ(bytes[25], 0);   // colour type gray
  int w = 0, h = 0, depth = 0, type = -1;
  const std::vector<std::uint8_t> raw = raw_rows(path, w, h, depth, type);
  EXPECT_EQ(w, 41);
  EXPECT_EQ(h, 17);
  EXPECT_EQ(depth, 16);
  EXPECT_EQ(type, PNG_COLOR_TYPE_GRAY);
  ASSERT_EQ(raw.size(), v.size() * 2);
  for (std::size_t i = 0; i < v.size(); ++i) {
    ASSERT_EQ(raw[2 * i], v[i] >> 8) << "sample " << i;
    ASSERT_EQ(raw[2 * i + 1], v[i] & 0xFF) << "sample " << i;
  }
  EXPECT_EQ(raw[4], 0x01);
  EXPECT_EQ(raw[5], 0x02);
  const Gray16Image back = read_png_gray16(path);
  EXPECT_EQ(back.width, 41);
  EXPECT_EQ(back.height, 17);
  EXPECT_EQ(back.values, v);
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(PngGray16, EveryZlibLevelGivesTheSamePixels) {
  TempDir dir;
  const std::vector<std::uint16_t> v = depth_ramp(64, 9);
  for (int level : {0, 1, 6, 9}) {
    const std::string path = dir.path("l" + std::to_string(level) + ".png");
    write_png_gray16(path, 64, 9, v, level);
    EXPECT_EQ(read_png_gray16(path).values, v) << "level " << level;
  }
  EXPECT_NE(io_error_of([&] { write_png_gray16(dir.path("x.png"), 64, 9, v, 10); }).find("zlib level 10"),
            std::string::npos);
}

TEST(PngGray16, RefusesSizesThatDoNotMatchTheValues) {
  TempDir dir;
  const std::string path = dir.path("bad.png");
  EXPECT_EQ(io_error_of([&] { write_png_gray16(path, 4, 4, depth_ramp(4, 3)); }),
            path + ": 12 values of pixels for a 4 x 4 16-bit gray image (needs 16)");
  EXPECT_FALSE(std::filesystem::exists(path));
}

std::string read_error(const std::string& path) {
  try {
    read_png_gray16(path);
  } catch (const IoError& e) {
    return e.what();
  }
  return "no IoError";
}

TEST(PngGray16, TheReaderRefusesOtherPngsAndDamagedFiles) {
  TempDir dir;
  const std::string rgb = dir.path("rgb.png");
  write_png(rgb, 5, 5, gradient(5, 5));
  EXPECT_EQ(read_error(rgb), rgb + ": is a 8-bit PNG of colour type 2, not 16-bit grayscale");
  const std::string none = dir.path("none.png");
  test::write_file(none, std::vector<std::uint8_t>{'G', 'I', 'F', '8', '9', 'a', 0, 0, 0});
  EXPECT_EQ(read_error(none), none + ": is not a PNG file (no PNG signature)");
  EXPECT_EQ(read_error(dir.path("missing.png")).rfind(dir.path("missing.png") + ": cannot open", 0), 0u);

  const std::string good = dir.path("good.png");
  write_png_gray16(good, 200, 50, depth_ramp(200, 50), 6);
  const std::vector<std::uint8_t> bytes = test::read_file(good);
  // Cut anywhere after the signature, and a flipped byte in every part of the file: an IoError
  // every time, never a crash or an image.
  for (std::size_t cut = 8; cut < bytes.size(); cut += 97) {
    const std::string p = dir.path("cut.png");
    test::write_file(p, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(cut)));
    EXPECT_EQ(read_error(p).rfind(p + ": ", 0), 0u) << "cut at " << cut;
  }
  for (std::size_t at = 8; at < bytes.size(); at += 89) {
    std::vector<std::uint8_t> bad = bytes;
    bad[at] ^= 0x5A;
    const std::string p = dir.path("flip.png");
    test::write_file(p, bad);
    EXPECT_EQ(read_error(p).rfind(p + ": ", 0), 0u) << "byte " << at << " flipped";
  }
}

TEST(PngGray16, TheReaderRefusesAHeaderAskingForTooManyPixels) {
  TempDir dir;
  // A valid 16-bit gray PNG header declaring 100000 x 100000 pixels (10^10), then the start of an
  // (empty) IDAT, each chunk with its CRC: libpng itself accepts it up to the image data.
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  auto chunk = [&png](const std::vector<std::uint8_t>& type_and_data) {
    const auto n = static_cast<std::uint32_t>(type_and_data.size() - 4);
    for (int k = 3; k >= 0; --k) png.push_back(static_cast<std::uint8_t>(n >> (8 * k)));
    png.insert(png.end(), type_and_data.begin(), type_and_data.end());
    const auto crc = static_cast<std::uint32_t>(crc32(0, type_and_data.data(), static_cast<uInt>(type_and_data.size())));
    for (int k = 3; k >= 0; --k) png.push_back(static_cast<std::uint8_t>(crc >> (8 * k)));
  };
  chunk({'I', 'H', 'D', 'R', 0, 1, 0x86, 0xA0, 0, 1, 0x86, 0xA0, 16, 0, 0, 0, 0});
  chunk({'I', 'D', 'A', 'T'});
  const std::string p = dir.path("huge.png");
  test::write_file(p, png);
  EXPECT_EQ(read_error(p), p + ": 100000 x 100000 pixels is more than the 67108864 a depth image may hold");
}

}  // namespace
}  // namespace armap::io
