#include <png.h>

#include <array>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "armap/io/io_error.hpp"
#include "armap/io/png.hpp"
#include "png_error_sink.hpp"

namespace armap::io {
namespace {

// The libpng read state and its file, released on every way out (the setjmp functions below own
// nothing that needs a destructor).
struct PngReadState {
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngErrorSink sink;

  ~PngReadState() {
    if (png != nullptr) png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
    if (file != nullptr) std::fclose(file);
  }
};

struct PngHeader {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0, interlace = 0;
};

// Reads up to the image data. Empty string on success, libpng's message otherwise.
const char* read_header(PngReadState& s, PngHeader& h) {
  if (setjmp(s.sink.jump) != 0) return s.sink.message;
  png_init_io(s.png, s.file);
  png_set_sig_bytes(s.png, 8);
  // A hostile header must not make libpng (or us) allocate without bound.
  png_set_user_limits(s.png, static_cast<png_uint_32>(kMaxPngSide), static_cast<png_uint_32>(kMaxPngSide));
  png_set_chunk_malloc_max(s.png, 8u << 20);
  png_read_info(s.png, s.info);
  png_get_IHDR(s.png, s.info, &h.width, &h.height, &h.bit_depth, &h.color_type, &h.interlace, nullptr, nullptr);
  return "";
}

// Reads every row into `rows` (big-endian samples) and the chunks up to IEND.
const char* read_rows(PngReadState& s, png_bytepp rows) {
  if (setjmp(s.sink.jump) != 0) return s.sink.message;
  png_set_interlace_handling(s.png);
  png_read_update_info(s.png, s.info);
  png_read_image(s.png, rows);
  png_read_end(s.png, nullptr);
  return "";
}

}  // namespace

Gray16Image read_png_gray16(const std::string& path) {
  PngReadState s;
  s.file = std::fopen(path.c_str(), "rb");
  if (s.file == nullptr) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  std::array<png_byte, 8> signature{};
  if (std::fread(signature.data(), 1, signature.size(), s.file) != signature.size() ||
      png_sig_cmp(signature.data(), 0, signature.size()) != 0) {
    throw IoError(path, "is not a PNG file (no PNG signature)");
  }
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s.sink, on_png_error, on_png_warning);
  if (s.png == nullptr) throw IoError(path, "libpng cannot create a read struct (out of memory)");
  s.info = png_create_info_struct(s.png);
  if (s.info == nullptr) throw IoError(path, "libpng cannot create an info struct (out of memory)");
  PngHeader h;
  if (const std::string failure = read_header(s, h); !failure.empty()) throw IoError(path, "libpng: " + failure);
  if (h.bit_depth != 16 || h.color_type != PNG_COLOR_TYPE_GRAY) {
    throw IoError(path, "is a " + std::to_string(h.bit_depth) + "-bit PNG of colour type " +
                            std::to_string(h.color_type) + ", not 16-bit grayscale");
  }
  const std::size_t pixels = static_cast<std::size_t>(h.width) * h.height;
  if (pixels > kMaxPngReadPixels) {
    throw IoError(path, std::to_string(h.width) + " x " + std::to_string(h.height) + " pixels is more than the " +
                            std::to_string(kMaxPngReadPixels) + " a depth image may hold");
  }
  std::vector<png_byte> bytes(pixels * 2);
  std::vector<png_bytep> rows(h.height);
  for (png_uint_32 y = 0; y < h.height; ++y) rows[y] = bytes.data() + static_cast<std::size_t>(y) * h.width * 2;
  if (const std::string failure = read_rows(s, rows.data()); !failure.empty()) throw IoError(path, "libpng: " + failure);
  Gray16Image image;
  image.width = static_cast<int>(h.width);
  image.height = static_cast<int>(h.height);
  image.values.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i)
    image.values[i] = static_cast<std::uint16_t>((bytes[2 * i] << 8) | bytes[2 * i + 1]);
  return image;
}

}  // namespace armap::io
