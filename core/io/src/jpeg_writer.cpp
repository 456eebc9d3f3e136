#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "armap/io/durable_file.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/jpeg.hpp"
#include "jpeg_error_sink.hpp"

namespace armap::io {
namespace {

// The compressor and its memory destination, released on every way out.
struct JpegEncodeState {
  jpeg_compress_struct cinfo{};
  JpegErrorSink sink;
  unsigned char* buffer = nullptr;  // jpeg_mem_dest's, malloc'ed by libjpeg
  unsigned long size = 0;
  bool created = false;

  ~JpegEncodeState() {
    if (created) jpeg_destroy_compress(&cinfo);
    std::free(buffer);
  }
};

// Empty string on success, libjpeg's message otherwise; only trivially destructible locals.
const char* encode(JpegEncodeState& s, int width, int height, const std::uint8_t* rgb, int quality) {
  s.cinfo.err = install_jpeg_errors(s.sink, false);
  if (setjmp(s.sink.jump) != 0) return s.sink.message;
  jpeg_create_compress(&s.cinfo);
  s.created = true;
  jpeg_mem_dest(&s.cinfo, &s.buffer, &s.size);
  s.cinfo.image_width = static_cast<JDIMENSION>(width);
  s.cinfo.image_height = static_cast<JDIMENSION>(height);
  s.cinfo.input_components = 3;
  s.cinfo.in_color_space = JCS_RGB;
  jpeg_set_defaults(&s.cinfo);  // YCbCr, 4:2:0, baseline Huffman tables
  jpeg_set_quality(&s.cinfo, quality, TRUE);
  s.cinfo.dct_method = JDCT_ISLOW;  // exact integer DCT (the SIMD and C paths give the same bytes)
  jpeg_start_compress(&s.cinfo, TRUE);
  const std::size_t stride = static_cast<std::size_t>(width) * 3;
  constexpr int kRowsPerCall = 16;  // one MCU row of 4:2:0
  JSAMPROW rows[kRowsPerCall];
  while (s.cinfo.next_scanline < s.cinfo.image_height) {
    const JDIMENSION y0 = s.cinfo.next_scanline;
    JDIMENSION n = 0;
    for (; n < kRowsPerCall && y0 + n < s.cinfo.image_height; ++n) {
      // libjpeg's row type is not const; it only reads input rows.
      rows[n] = const_cast<JSAMPROW>(rgb + (y0 + n) * stride);
    }
    jpeg_write_scanlines(&s.cinfo, rows, n);
  }
  jpeg_finish_compress(&s.cinfo);
  return "";
}

std::string size_problem(int width, int height, std::size_t bytes, int quality) {
  if (width <= 0 || height <= 0 || width > kMaxJpegSide || height > kMaxJpegSide) {
    return "cannot encode a " + std::to_string(width) + " x " + std::to_string(height) +
           " JPEG (each side must be 1.." + std::to_string(kMaxJpegSide) + " pixels)";
  }
  const std::size_t expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3;
  if (bytes != expected) {
    return std::to_string(bytes) + " bytes of pixels for a " + std::to_string(width) + " x " + std::to_string(height) +
           " RGB image (needs " + std::to_string(expected) + ")";
  }
  if (quality < 1 || quality > 100) return "JPEG quality " + std::to_string(quality) + " is not in 1..100";
  return {};
}

}  // namespace

std::vector<std::uint8_t> encode_jpeg(int width, int height, std::span<const std::uint8_t> rgb, int quality) {
  if (const std::string problem = size_problem(width, height, rgb.size(), quality); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
  JpegEncodeState s;
  if (const std::string failure = encode(s, width, height, rgb.data(), quality); !failure.empty()) {
    throw std::runtime_error("libjpeg: " + failure);
  }
  return std::vector<std::uint8_t>(s.buffer, s.buffer + s.size);
}

void write_jpeg(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb, int quality) {
  if (const std::string problem = size_problem(width, height, rgb.size(), quality); !problem.empty()) {
    throw IoError(path, problem);
  }
  std::vector<std::uint8_t> bytes;
  try {
    bytes = encode_jpeg(width, height, rgb, quality);
  } catch (const std::exception& e) {
    throw IoError(path, e.what());
  }
  write_file_durably(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace armap::io
