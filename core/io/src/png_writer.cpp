#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>

#include "armap/io/durable_file.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/png.hpp"

namespace armap::io {
namespace {

// libpng reports errors through a callback that must not return; longjmp is its documented way out
// (a C++ exception must not unwind through libpng's C frames). The message is kept here until the
// setjmp site turns it into an IoError.
struct PngErrorSink {
  std::jmp_buf jump;
  char message[256] = {};
};

[[noreturn]] void on_png_error(png_structp png, png_const_charp msg) {
  auto* sink = static_cast<PngErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", msg);
  std::longjmp(sink->jump, 1);
}

void on_png_warning(png_structp, png_const_charp) {}  // warnings (none for plain RGB) are not failures

// Encodes into an open file. Returns an empty string on success, libpng's message otherwise. Only
// trivially destructible locals live here, so the longjmp skips no destructor.
const char* encode(std::FILE* file, int width, int height, const std::uint8_t* rgb, PngErrorSink& sink) {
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
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y) png_write_row(png, rgb + static_cast<std::size_t>(y) * stride);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return "";
}

}  // namespace

void write_png(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb) {
  if (width <= 0 || height <= 0 || width > kMaxPngSide || height > kMaxPngSide) {
    throw IoError(path, "cannot write a " + std::to_string(width) + " x " + std::to_string(height) +
                            " PNG (each side must be 1.." + std::to_string(kMaxPngSide) + " pixels)");
  }
  const std::size_t expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3;
  if (rgb.size() != expected) {
    throw IoError(path, std::to_string(rgb.size()) + " bytes of pixels for a " + std::to_string(width) + " x " +
                            std::to_string(height) + " RGB image (needs " + std::to_string(expected) + ")");
  }
  const std::string partial = path + ".partial";
  std::FILE* file = std::fopen(partial.c_str(), "wb");
  if (file == nullptr) throw IoError(partial, std::string("cannot create: ") + std::strerror(errno));
  PngErrorSink sink;
  const std::string failure = encode(file, width, height, rgb.data(), sink);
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

}  // namespace armap::io
