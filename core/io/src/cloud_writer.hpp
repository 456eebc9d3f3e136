// Internal: the buffered output both cloud writers use (one write call per MiB, not per value).
#pragma once

#include <cstdint>
#include <string>

#include "armap/io/byte_order.hpp"
#include "armap/io/file_handle.hpp"
#include "armap/io/io_error.hpp"
#include "armap/io/point_cloud.hpp"
#include "text_format.hpp"

namespace armap::io::detail {

class CloudOutput {
 public:
  CloudOutput(const std::string& path, const PointCloud& cloud) {
    if (std::string why = point_cloud_problem(cloud); !why.empty()) throw IoError(path, "cannot write cloud: " + why);
    file_ = FileHandle(path, FileHandle::Mode::kCreate);
    buf_.reserve(kFlushAt + 256);
  }

  std::string& text() { return buf_; }
  void maybe_flush() {
    if (buf_.size() >= kFlushAt) flush();
  }
  void flush() {
    file_.write(buf_.data(), buf_.size());
    buf_.clear();
  }
  void close() {
    flush();
    file_.close();
  }

  void f32(float v, bool big) { scalar<4>(big ? store_be32 : store_le32, std::bit_cast<std::uint32_t>(v)); }
  void f64(double v, bool big) { scalar<8>(big ? store_be64 : store_le64, std::bit_cast<std::uint64_t>(v)); }
  void u16(std::uint16_t v, bool big) { scalar<2>(big ? store_be16 : store_le16, v); }

 private:
  template <std::size_t N, typename Store, typename T>
  void scalar(Store store, T v) {
    std::uint8_t b[N];
    store(b, v);
    buf_.append(reinterpret_cast<const char*>(b), N);
  }

  static constexpr std::size_t kFlushAt = std::size_t{1} << 20;
  FileHandle file_;
  std::string buf_;
};

}  // namespace armap::io::detail
