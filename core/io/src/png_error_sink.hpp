// libpng reports errors through a callback that must not return; longjmp is its documented way out
// (a C++ exception must not unwind through libpng's C frames). The message is kept here until the
// setjmp site turns it into an IoError. Shared by the PNG writer and reader.
#pragma once

#include <png.h>

#include <csetjmp>
#include <cstdio>

namespace armap::io {

struct PngErrorSink {
  std::jmp_buf jump;
  char message[256] = {};
};

[[noreturn]] inline void on_png_error(png_structp png, png_const_charp msg) {
  auto* sink = static_cast<PngErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", msg);
  std::longjmp(sink->jump, 1);
}

inline void on_png_warning(png_structp, png_const_charp) {}  // warnings (none for plain RGB) are not failures

}  // namespace armap::io
