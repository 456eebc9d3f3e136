// encode_jpeg / write_jpeg and decode_jpeg / read_jpeg: what is written is a baseline JPEG that
// libjpeg decodes back to the pixels within JPEG's loss, the same pixels give the same bytes, and
// the reader turns every damaged, cut, hostile or foreign file into an IoError naming it.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "armap/io/jpeg.hpp"
#include "armap/io/png.hpp"
#include "io_test_util.hpp"

namespace armap::io {
namespace {

using test::io_error_of;
using test::TempDir;

// Smooth colour fields (JPEG keeps them within a few levels) with odd sizes (partial MCUs).
std::vector<std::uint8_t> smooth(int w, int h) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * w + x) * 3];
      p[0] = static_cast<std::uint8_t>(128 + 100 * std::sin(x * 0.05));
      p[1] = static_cast<std::uint8_t>(128 + 100 * std::cos(y * 0.04));
      p[2] = static_cast<std::uint8_t>((x + y) * 255 / (w + h));
    }
  }
  return rgb;
}

double mean_abs_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(int{a[i]} - int{b[i]});
  return sum / static_cast<double>(a.size());
}

std::string read_error(const std::string& path) {
  try {
    read_jpeg(path);
  } catch (const IoError& e) {
    return e.what();
  }
  return "no IoError";
}

TEST(Jpeg, RoundTripsWithinJpegLossAndIsABaselineJfif) {
  TempDir dir;
  const std::string path = dir.path("a.jpg");
  const std::vector<std::uint8_t> rgb = smooth(333, 211);
  write_jpeg(path, 333, 211, rgb, 90);
  const std::vector<std::uint8_t> bytes = test::read_file(path);
  ASSERT_GT(bytes.size(), 4u);
  EXPECT_EQ(bytes[0], 0xFF);
  EXPECT_EQ(bytes[1], 0xD8);
  EXPECT_EQ(bytes[bytes.size() - 2], 0xFF);
  EXPECT_EQ(bytes[bytes.size() - 1], 0xD9);  // end of image
  bool baseline = false;
  for (std::size_t i = 0; i + 1 < bytes.size(); ++i) baseline |= bytes[i] == 0xFF && bytes[i + 1] == 0xC0;  // SOF0
  EXPECT_TRUE(baseline);
  const RgbImage back = read_jpeg(path);
  EXPECT_EQ(back.width, 333);
  EXPECT_EQ(back.height, 211);
  ASSERT_EQ(back.rgb.size(), rgb.size());
  EXPECT_LT(mean_abs_difference(back.rgb, rgb), 2.0);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(Jpeg, TheSamePixelsGiveTheSameBytesAndQualityTradesSize) {
  const std::vector<std::uint8_t> rgb = smooth(160, 120);
  EXPECT_EQ(encode_jpeg(160, 120, rgb, 90), encode_jpeg(160, 120, rgb, 90));
  EXPECT_LT(encode_jpeg(160, 120, rgb, 30).size(), encode_jpeg(160, 120, rgb, 95).size());
  std::vector<std::uint8_t> other = rgb;
  other[1000] ^= 0x80;
  EXPECT_NE(encode_jpeg(160, 120, other, 90), encode_jpeg(160, 120, rgb, 90));
}

TEST(Jpeg, RefusesBadSizesAndQualities) {
  TempDir dir;
  const std::string path = dir.path("bad.jpg");
  EXPECT_EQ(io_error_of([&](const std::string& p) { write_jpeg(p, 4, 4, smooth(4, 3)); }, path),
            path + ": 36 bytes of pixels for a 4 x 4 RGB image (needs 48)");
  EXPECT_EQ(io_error_of([&](const std::string& p) { write_jpeg(p, 4, 3, smooth(4, 3), 0); }, path),
            path + ": JPEG quality 0 is not in 1..100");
  EXPECT_NE(io_error_of([&](const std::string& p) { write_jpeg(p, 0, 3, {}); }, path).find("cannot encode a 0 x 3"),
            std::string::npos);
  EXPECT_THROW(encode_jpeg(70000, 1, std::vector<std::uint8_t>(210000)), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Jpeg, TheReaderRefusesForeignCutAndDamagedFiles) {
  TempDir dir;
  const std::string png = dir.path("p.png");
  write_png(png, 3, 3, std::vector<std::uint8_t>(27, 9));
  EXPECT_EQ(read_error(png), png + ": is not a JPEG (no FF D8 FF start of image)");
  EXPECT_EQ(read_error(dir.path("missing.jpg")).rfind(dir.path("missing.jpg") + ": cannot open", 0), 0u);

  const std::string good = dir.path("good.jpg");
  write_jpeg(good, 120, 80, smooth(120, 80), 90);
  const std::vector<std::uint8_t> bytes = test::read_file(good);
  // Cut anywhere: libjpeg would fill the rest with grey and warn; here it is an error.
  for (std::size_t cut = 3; cut + 2 < bytes.size(); cut += 53) {
    const std::string p = dir.path("cut.jpg");
    test::write_file(p, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(cut)));
    EXPECT_EQ(read_error(p).rfind(p + ": ", 0), 0u) << "cut at " << cut;
  }
  // Flipped bytes in the headers (markers, tables, frame header) never crash; where libjpeg
  // notices, it is an IoError naming the file, and what decodes has the size the header says.
  std::size_t refused = 0;
  for (std::size_t at = 2; at < 620 && at < bytes.size(); ++at) {
    std::vector<std::uint8_t> bad = bytes;
    bad[at] ^= 0xA5;
    try {
      const RgbImage img = decode_jpeg(bad, "flip.jpg");
      EXPECT_EQ(img.rgb.size(), static_cast<std::size_t>(img.width) * img.height * 3);
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("flip.jpg: ", 0), 0u) << e.what();
      ++refused;
    }
  }
  EXPECT_GT(refused, 100u);
}

// The size from the headers alone: what write_jpeg wrote; a file cut before its first scan, a
// foreign one or a missing one is an IoError naming it.
TEST(Jpeg, TheSizeComesFromTheHeadersAndBadFilesAreNamed) {
  TempDir dir;
  const std::string good = dir.path("lens0.jpg");
  write_jpeg(good, 121, 77, smooth(121, 77), 90);
  const JpegSize size = read_jpeg_size(good);
  EXPECT_EQ(size.width, 121);
  EXPECT_EQ(size.height, 77);
  const std::vector<std::uint8_t> bytes = test::read_file(good);
  const auto size_error = [](std::span<const std::uint8_t> b) {
    return io_error_of([&](const std::string& name) { jpeg_size(b, name); }, "cut.jpg");
  };
  for (const std::size_t cut : {std::size_t{0}, std::size_t{2}, std::size_t{20}, std::size_t{150}}) {
    EXPECT_EQ(size_error(std::span<const std::uint8_t>(bytes).first(cut)).rfind("cut.jpg: ", 0), 0u) << "cut at " << cut;
  }
  EXPECT_NE(size_error(std::vector<std::uint8_t>(64, 0x5A)).find("is not a JPEG"), std::string::npos);
  const std::string missing = dir.path("missing.jpg");
  EXPECT_EQ(io_error_of([](const std::string& p) { read_jpeg_size(p); }, missing).rfind(missing + ": cannot open", 0), 0u);
}

TEST(Jpeg, TheReaderRefusesAFrameOfTooManyPixels) {
  // SOI, then a baseline frame header (SOF0) declaring 65000 x 65000 pixels, 3 components.
  const std::vector<std::uint8_t> bytes = {0xFF, 0xD8, 0xFF, 0xC0, 0x00, 0x11, 0x08, 0xFD, 0xE8, 0xFD, 0xE8,
                                           0x03, 0x01, 0x22, 0x00, 0x02, 0x11, 0x01, 0x03, 0x11, 0x01,
                                           0xFF, 0xDA, 0x00, 0x0C, 0x03, 0x01, 0x00, 0x02, 0x11, 0x03, 0x11,
                                           0x00, 0x3F, 0x00, 0xFF, 0xD9};
  try {
    decode_jpeg(bytes, "huge.jpg");
    ADD_FAILURE() << "decoded";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "huge.jpg: 65000 x 65000 pixels is more than the 67108864 an image may hold");
  }
}

}  // namespace
}  // namespace armap::io
