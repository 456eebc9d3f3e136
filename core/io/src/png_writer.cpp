#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "armap/io/durable_file.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/png.hpp"
#include "png_error_sink.hpp"

namespace armap::io {
namespace {

// What one write encodes: the header fields and where each row's bytes come from (a row of an
// 8-bit image is its own memory; a 16-bit row is converted to big-endian in `scratch` first).
struct PngRows {
  int width = 0, height = 0;
  int bit_depth = 8;
  int color_type = PNG_COLOR_TYPE_RGB;
  int zlib_level = -1;  // -1: libpng's default
  const std::uint8_t* rgb = nullptr;
  const std::uint16_t* gray16 = nullptr;
  std::uint8_t* scratch = nullptr;  // width * 2 bytes for gray16

  const std::uint8_t* row(int y) const {
    if (rgb != nullptr) return rgb + static_cast<std::size_t>(y) * static_cast<std::size_t>(width) * 3;
    const std::uint16_t* src = gray16 + static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    for (int x = 0; x < width; ++x) {
      scratch[2 * x] = static_cast<std::uint8_t>(src[x] >> 8);  // PNG samples are big-endian
      scratch[2 * x + 1] = static_cast<std::uint8_t>(src[x] & 0xFF);
    }
    return scratch;
  }
};

// Encodes into an open file. Returns an empty string on success, libpng's message otherwise. Only
// trivially destructible locals live here, so the longjmp skips no destructor.
const char* encode(std::FILE* file, const PngRows& rows, PngErrorSink& sink) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
  if (png == nullptr) return "libpng cannot create a write struct (out of memory)";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return "libpng cannot create an info struct (out of memory)";
  }
  if (setjmp(sink.jump) != 0) {
    png_destroy_write_struct(&png, &info);
    return sink.message;
  }
  png_init_io(png, file);
  if (rows.zlib_level >= 0) png_set_compression_level(png, rows.zlib_level);
  png_set_IHDR(png, info, static_cast<png_uint_32>(rows.width), static_cast<png_uint_32>(rows.height), rows.bit_depth,
               rows.color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < rows.height; ++y) png_write_row(png, rows.row(y));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return "";
}

void check_size(const std::string& path, int width, int height, std::size_t samples, std::size_t per_pixel,
                const char* kind) {
  if (width <= 0 || height <= 0 || width > kMaxPngSide || height > kMaxPngSide) {
    throw IoError(path, "cannot write a " + std::to_string(width) + " x " + std::to_string(height) +
                            " PNG (each side must be 1.." + std::to_string(kMaxPngSide) + " pixels)");
  }
  const std::size_t expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * per_pixel;
  if (samples != expected) {
    throw IoError(path, std::to_string(samples) + (per_pixel == 3 ? " bytes" : " values") + " of pixels for a " +
                            std::to_string(width) + " x " + std::to_string(height) + " " + kind + " image (needs " +
                            std::to_string(expected) + ")");
  }
}

void write_rows(const std::string& path, const PngRows& rows) {
  const std::string partial = path + ".partial";
  std::FILE* file = std::fopen(partial.c_str(), "wb");
  if (file == nullptr) throw IoError(partial, std::string("cannot create: ") + std::strerror(errno));
  PngErrorSink sink;
  const std::string failure = encode(file, rows, sink);
  // A full disk shows at the flush or the fsync, not always at the first fwrite libpng made.
  const bool flushed = failure.empty() && std::fflush(file) == 0 && ::fsync(fileno(file)) == 0;
  const int err = errno;
  const bool closed = std::fclose(file) == 0;
  if (!failure.empty() || !flushed || !closed) {
    std::remove(partial.c_str());
    throw IoError(partial, !failure.empty() ? "libpng: " + failure
                                            : std::string("write failed: ") + std::strerror(flushed ? errno : err));
  }
  rename_durably(partial, path);
}

}  // namespace

void write_png(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb) {
  check_size(path, width, height, rgb.size(), 3, "RGB");
  PngRows rows;
  rows.width = width;
  rows.height = height;
  rows.rgb = rgb.data();
  write_rows(path, rows);
}

void write_png_gray16(const std::string& path, int width, int height, std::span<const std::uint16_t> values,
                      int zlib_level) {
  check_size(path, width, height, values.size(), 1, "16-bit gray");
  if (zlib_level < 0 || zlib_level > 9) {
    throw IoError(path, "zlib level " + std::to_string(zlib_level) + " (expected 0..9)");
  }
  std::vector<std::uint8_t> scratch(static_cast<std::size_t>(width) * 2);
  PngRows rows;
  rows.width = width;
  rows.height = height;
  rows.bit_depth = 16;
  rows.color_type = PNG_COLOR_TYPE_GRAY;
  rows.zlib_level = zlib_level;
  rows.gray16 = values.data();
  rows.scratch = scratch.data();
  write_rows(path, rows);
}

}  // namespace armap::io
