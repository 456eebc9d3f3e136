// libjpeg reports errors through error_exit, which must not return; longjmp is its documented way
// out (a C++ exception must not unwind through libjpeg's C frames). The message is kept here until
// the setjmp site turns it into an IoError. While decoding, warnings (corrupt or cut data that
// libjpeg would paper over) take the same way out.
#pragma once

// clang-format off
#include <cstdio>   // jpeglib.h needs FILE and size_t declared first
#include <jpeglib.h>
// clang-format on

#include <csetjmp>

namespace armap::io {

struct JpegErrorSink {
  jpeg_error_mgr mgr;  // first member: libjpeg hands back a pointer to it
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
  bool warnings_fatal = false;
};

[[noreturn]] inline void on_jpeg_error(j_common_ptr cinfo) {
  auto* sink = reinterpret_cast<JpegErrorSink*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, sink->message);
  std::longjmp(sink->jump, 1);
}

inline void on_jpeg_message(j_common_ptr cinfo, int level) {
  auto* sink = reinterpret_cast<JpegErrorSink*>(cinfo->err);
  if (level >= 0 || !sink->warnings_fatal) return;  // trace messages, or a warning while encoding
  (*cinfo->err->format_message)(cinfo, sink->message);
  std::longjmp(sink->jump, 1);
}

inline jpeg_error_mgr* install_jpeg_errors(JpegErrorSink& sink, bool warnings_fatal) {
  jpeg_error_mgr* mgr = jpeg_std_error(&sink.mgr);
  mgr->error_exit = on_jpeg_error;
  mgr->emit_message = on_jpeg_message;
  sink.warnings_fatal = warnings_fatal;
  return mgr;
}

}  // namespace armap::io
