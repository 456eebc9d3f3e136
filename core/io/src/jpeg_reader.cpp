#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "armap/io/io_error.hpp"
#include "armap/io/jpeg.hpp"
#include "jpeg_error_sink.hpp"

namespace armap::io {
namespace {

// A progress monitor that stops a progressive JPEG with a flood of scans (each scan re-runs the
// whole image through the decoder: a small hostile file could otherwise take minutes).
struct ScanLimit {
  jpeg_progress_mgr mgr;  // first member: libjpeg hands back a pointer to it
  JpegErrorSink* sink = nullptr;
};

void check_scans(j_common_ptr cinfo) {
  auto* limit = reinterpret_cast<ScanLimit*>(cinfo->progress);
  const auto* d = reinterpret_cast<j_decompress_ptr>(cinfo);
  if (d->input_scan_number > kMaxJpegScans) {
    std::snprintf(limit->sink->message, sizeof limit->sink->message, "more than %d progressive scans", kMaxJpegScans);
    std::longjmp(limit->sink->jump, 1);
  }
}

// The decompressor, released on every way out.
struct JpegDecodeState {
  jpeg_decompress_struct cinfo{};
  JpegErrorSink sink;
  ScanLimit scans;
  bool created = false;

  ~JpegDecodeState() {
    if (created) jpeg_destroy_decompress(&cinfo);
  }
};

// Up to the frame header. Empty string on success, libjpeg's message otherwise.
const char* read_header(JpegDecodeState& s, const std::uint8_t* data, std::size_t size) {
  s.cinfo.err = install_jpeg_errors(s.sink, true);
  if (setjmp(s.sink.jump) != 0) return s.sink.message;
  jpeg_create_decompress(&s.cinfo);
  s.created = true;
  s.cinfo.mem->max_memory_to_use = 1L << 30;
  s.scans.mgr.progress_monitor = check_scans;
  s.scans.sink = &s.sink;
  s.cinfo.progress = &s.scans.mgr;
  jpeg_mem_src(&s.cinfo, data, static_cast<unsigned long>(size));
  jpeg_read_header(&s.cinfo, TRUE);
  return "";
}

// Every scanline into `rgb` (output_width * output_height * 3 bytes, checked by the caller).
const char* read_pixels(JpegDecodeState& s, std::uint8_t* rgb) {
  if (setjmp(s.sink.jump) != 0) return s.sink.message;
  jpeg_start_decompress(&s.cinfo);
  if (s.cinfo.output_components != 3) return "the decoder did not give 3 components";
  const std::size_t stride = static_cast<std::size_t>(s.cinfo.output_width) * 3;
  while (s.cinfo.output_scanline < s.cinfo.output_height) {
    JSAMPROW row = rgb + s.cinfo.output_scanline * stride;
    jpeg_read_scanlines(&s.cinfo, &row, 1);
  }
  jpeg_finish_decompress(&s.cinfo);
  return "";
}

// The start of image, then the headers up to the first scan, each failure an IoError naming source.
void open_headers(JpegDecodeState& s, std::span<const std::uint8_t> bytes, const std::string& source) {
  if (bytes.size() < 3 || bytes[0] != 0xFF || bytes[1] != 0xD8 || bytes[2] != 0xFF) {
    throw IoError(source, "is not a JPEG (no FF D8 FF start of image)");
  }
  if (const std::string failure = read_header(s, bytes.data(), bytes.size()); !failure.empty()) {
    throw IoError(source, "libjpeg: " + failure);
  }
}

std::vector<std::uint8_t> read_whole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path, "read failed");
  return bytes;
}

}  // namespace

JpegSize jpeg_size(std::span<const std::uint8_t> bytes, const std::string& source) {
  JpegDecodeState s;
  open_headers(s, bytes, source);
  return {static_cast<int>(s.cinfo.image_width), static_cast<int>(s.cinfo.image_height)};
}

JpegSize read_jpeg_size(const std::string& path) { return jpeg_size(read_whole(path), path); }

RgbImage decode_jpeg(std::span<const std::uint8_t> bytes, const std::string& source) {
  JpegDecodeState s;
  open_headers(s, bytes, source);
  const J_COLOR_SPACE space = s.cinfo.jpeg_color_space;
  if (space != JCS_GRAYSCALE && space != JCS_RGB && space != JCS_YCbCr) {
    throw IoError(source, "colour space " + std::to_string(static_cast<int>(space)) +
                              " (CMYK or another) is not gray, RGB or YCbCr");
  }
  const std::size_t pixels = static_cast<std::size_t>(s.cinfo.image_width) * s.cinfo.image_height;
  if (pixels > kMaxJpegPixels) {
    throw IoError(source, std::to_string(s.cinfo.image_width) + " x " + std::to_string(s.cinfo.image_height) +
                              " pixels is more than the " + std::to_string(kMaxJpegPixels) + " an image may hold");
  }
  s.cinfo.out_color_space = JCS_RGB;
  s.cinfo.dct_method = JDCT_ISLOW;
  RgbImage image;
  image.width = static_cast<int>(s.cinfo.image_width);
  image.height = static_cast<int>(s.cinfo.image_height);
  image.rgb.resize(pixels * 3);
  if (const std::string failure = read_pixels(s, image.rgb.data()); !failure.empty()) {
    throw IoError(source, "libjpeg: " + failure);
  }
  return image;
}

RgbImage read_jpeg(const std::string& path) { return decode_jpeg(read_whole(path), path); }

}  // namespace armap::io
