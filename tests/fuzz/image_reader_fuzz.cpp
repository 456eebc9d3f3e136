// Fuzz target: core/io decode_jpeg (byte 0 even; the rest is the JPEG's bytes) and read_png_gray16
// (byte 0 odd; the rest is the file), the readers of the lens images and depth maps.
//
// Invariants checked besides "no crash, no sanitizer report, only IoError":
//   - an image read has a positive size within the reader's pixel bound and exactly its pixels;
//   - a JPEG read encodes again (encode_jpeg) and decodes to an image of the same size;
//   - a depth PNG reads the same twice.
#include <cstddef>
#include <cstdint>
#include <span>

#include "armap/io/io_error.hpp"
#include "armap/io/jpeg.hpp"
#include "armap/io/png.hpp"
#include "fuzz_check.hpp"
#include "fuzz_memory_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace armap::io;
  if (size == 0) return 0;
  if (data[0] % 2 == 0) {
    RgbImage img;
    try {
      img = decode_jpeg(std::span<const std::uint8_t>(data + 1, size - 1), "fuzz.jpg");
    } catch (const IoError&) {
      return 0;  // refused with a reason: the expected outcome for most inputs
    }
    FUZZ_CHECK(img.width > 0 && img.height > 0);
    const std::size_t pixels = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
    FUZZ_CHECK(pixels <= kMaxJpegPixels);
    FUZZ_CHECK(img.rgb.size() == pixels * 3);
    if (pixels > (std::size_t{1} << 20)) return 0;  // re-encoding a huge image only costs the fuzzer time
    const RgbImage again = decode_jpeg(encode_jpeg(img.width, img.height, img.rgb, 90), "again.jpg");
    FUZZ_CHECK(again.width == img.width && again.height == img.height);
    return 0;
  }
  armap::fuzz::MemoryFile file(data + 1, size - 1);
  Gray16Image depth;
  try {
    depth = read_png_gray16(file.path());
  } catch (const IoError&) {
    return 0;
  }
  FUZZ_CHECK(depth.width > 0 && depth.height > 0);
  const std::size_t pixels = static_cast<std::size_t>(depth.width) * static_cast<std::size_t>(depth.height);
  FUZZ_CHECK(pixels <= kMaxPngReadPixels);
  FUZZ_CHECK(depth.values.size() == pixels);
  FUZZ_CHECK(read_png_gray16(file.path()).values == depth.values);
  return 0;
}
