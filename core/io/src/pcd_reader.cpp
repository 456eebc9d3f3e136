#include <lzf.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "armap/io/byte_order.hpp"
#include "armap/io/pcd.hpp"
#include "cloud_reader.hpp"
#include "scalar_type.hpp"
#include "text_format.hpp"
#include "text_tokens.hpp"

namespace armap::io {

namespace {

using detail::CloudField;
using detail::ScalarType;

constexpr std::size_t kMaxHeaderLine = 1 << 16;  // FIELDS lines of wide descriptors (e.g. FPFH) are long
// An LZF back reference of 3 bytes copies at most 264 (liblzf lzf_d.c: len 7 + 255 + 2); literals
// expand less than 1:1.
constexpr std::uint64_t kLzfMaxExpansion = 88;

struct Field {
  std::string name;
  std::size_t size = 0;
  char type = 0;
  std::uint64_t count = 1;
  ScalarType scalar = ScalarType::kF32;
  CloudField role = CloudField::kIgnore;
  std::size_t offset = 0;
};

// The scalar a TYPE letter and SIZE declare; nothing for other combinations (F with SIZE 2, U with SIZE 3).
std::optional<ScalarType> pcd_type(char type, std::size_t size) {
  for (const ScalarType t : detail::kScalarTypes) {
    if (detail::pcd_type_letter(t) == type && detail::scalar_size(t) == size) return t;
  }
  return std::nullopt;
}

class PcdReader : detail::CloudFileReader {
 public:
  explicit PcdReader(const std::string& path) : CloudFileReader(path, "point") {}

  PointCloud read() {
    read_header();
    if (compressed_) {
      read_compressed();
    } else if (binary_) {
      read_binary();
    } else {
      read_ascii();
    }
    return builder_.take();
  }

 private:
  std::uint64_t header_count(std::string_view what) {
    std::uint64_t n = 0;
    if (tokens_.size() != 2 || !detail::parse_u64(tokens_[1], n)) {
      header_error("expected '" + std::string(what) + " <non-negative integer>'");
    }
    return n;
  }

  void read_header() {
    start("PCD");
    std::vector<std::string> size_text, type_text, count_text;  // tokens_ is reused per line
    std::optional<std::uint64_t> width, height, points;
    bool have_fields = false;
    std::string_view line;
    for (;;) {
      const detail::LineStatus status = in_.next_line(line, kMaxHeaderLine);
      if (status == detail::LineStatus::kTooLong)
        throw IoError::at_line(path_, line_ + 1, "header line longer than 64 KiB");
      if (status != detail::LineStatus::kLine) {
        throw IoError::at_line(path_, line_ + 1, "file ends inside the header (no DATA line)");
      }
      ++line_;
      detail::split_blanks(line, tokens_);
      if (tokens_.empty()) continue;
      if (tokens_[0].front() == '#') {
        // "# armap stamp_tst_us N" (PCL writes its comments with the blank too)
        if (tokens_[0] == "#") header_comment(std::span(tokens_).subspan(1));
        continue;
      }
      const std::string_view key = tokens_[0];
      auto rest = [&](std::vector<std::string>& out) { out.assign(tokens_.begin() + 1, tokens_.end()); };
      if (key == "VERSION" || key == "VIEWPOINT") {
        continue;  // the viewpoint is metadata; points are stored in the cloud's own frame
      } else if (key == "FIELDS" || key == "COLUMNS") {
        if (tokens_.size() < 2) header_error("FIELDS lists no field");
        fields_.clear();
        for (std::size_t i = 1; i < tokens_.size(); ++i) fields_.push_back(Field{std::string(tokens_[i])});
        have_fields = true;
      } else if (key == "SIZE") {
        rest(size_text);
      } else if (key == "TYPE") {
        rest(type_text);
      } else if (key == "COUNT") {
        rest(count_text);
      } else if (key == "WIDTH") {
        width = header_count("WIDTH");
      } else if (key == "HEIGHT") {
        height = header_count("HEIGHT");
      } else if (key == "POINTS") {
        points = header_count("POINTS");
      } else if (key == "DATA") {
        if (tokens_.size() != 2) header_error("expected 'DATA ascii|binary'");
        if (tokens_[1] == "ascii") {
          binary_ = false;
        } else if (tokens_[1] == "binary") {
          binary_ = true;
        } else if (tokens_[1] == "binary_compressed") {
          binary_ = true;
          compressed_ = true;
        } else {
          header_error("unknown DATA format " + detail::quoted(tokens_[1]));
        }
        break;
      } else {
        header_error("unknown header keyword " + detail::quoted(key));
      }
    }
    if (!have_fields) header_error("header has no FIELDS line");
    if (size_text.size() != fields_.size()) {
      header_error("SIZE has " + std::to_string(size_text.size()) + " entries for " + std::to_string(fields_.size()) +
                   " fields");
    }
    if (type_text.size() != fields_.size()) {
      header_error("TYPE has " + std::to_string(type_text.size()) + " entries for " + std::to_string(fields_.size()) +
                   " fields");
    }
    if (!count_text.empty() && count_text.size() != fields_.size()) {
      header_error("COUNT has " + std::to_string(count_text.size()) + " entries for " + std::to_string(fields_.size()) +
                   " fields");
    }
    std::size_t offset = 0;
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      Field& f = fields_[i];
      std::uint64_t size = 0;
      if (!detail::parse_u64(size_text[i], size) || type_text[i].size() != 1) {
        header_error("field '" + f.name + "': bad SIZE/TYPE");
      }
      const auto scalar = pcd_type(type_text[i][0], static_cast<std::size_t>(size));
      if (!scalar) {
        header_error("field '" + f.name + "': unsupported TYPE " + type_text[i] + " with SIZE " + size_text[i]);
      }
      f.scalar = *scalar;
      f.size = static_cast<std::size_t>(size);
      f.type = type_text[i][0];
      // A count that big cannot describe a real point; it would only overflow the stride.
      if (!count_text.empty() && (!detail::parse_u64(count_text[i], f.count) || f.count == 0 || f.count > 1'000'000)) {
        header_error("field '" + f.name + "': COUNT must be 1..1000000");
      }
      f.offset = offset;
      offset += f.size * static_cast<std::size_t>(f.count);
      f.role = f.count == 1 ? detail::cloud_field_for(f.name, f.type == 'F') : CloudField::kIgnore;
      if (std::string why = builder_.declare(f.role, f.name, f.scalar == ScalarType::kF32); !why.empty()) header_error(why);
      values_per_point_ += static_cast<std::size_t>(f.count);
    }
    stride_ = offset;
    if (std::string why = builder_.finish_declaration(); !why.empty()) header_error("cloud has " + why);
    if (points && width && height && *points != *width * *height) {
      header_error("POINTS " + std::to_string(*points) + " is not WIDTH x HEIGHT = " + std::to_string(*width) + " x " +
                   std::to_string(*height));
    }
    if (points) {
      points_ = *points;
    } else if (width) {
      points_ = *width * height.value_or(1);
    } else {
      header_error("header has neither POINTS nor WIDTH");
    }
  }

  [[noreturn]] void truncated(std::uint64_t complete) {
    throw IoError(path_, std::string(binary_ ? "binary" : "ascii") + " data truncated: " + std::to_string(complete) +
                             " of " + std::to_string(points_) + " points complete");
  }

  void read_binary() {
    const std::uint64_t possible = bytes_left() / stride_;
    // Checked before allocating, so a header that lies about POINTS costs nothing.
    if (points_ > possible) truncated(possible);
    if (points_ == 0) return;
    builder_.reserve(static_cast<std::size_t>(points_));
    std::vector<std::uint8_t> record(stride_);  // no larger than the file, checked above
    for (std::uint64_t i = 0; i < points_; ++i) {
      if (in_.read(record.data(), stride_) != stride_) truncated(i);
      for (const Field& f : fields_) {
        if (f.role != CloudField::kIgnore) {
          builder_.set(f.role, detail::load_scalar(f.scalar, record.data() + f.offset, false));
        }
      }
      commit(i);
    }
  }

  // PCL's binary_compressed: u32 compressed size, u32 uncompressed size (little endian), then LZF
  // data that expands to the points field by field (every point's x, then every point's y, ...).
  void read_compressed() {
    std::uint8_t sizes[8];
    const std::size_t got = in_.read(sizes, sizeof sizes);
    if (got == 0 && points_ == 0) return;
    if (got != sizeof sizes) compressed_error("data ends before its two size words");
    const std::uint32_t compressed = load_le32(sizes);
    const std::uint32_t expanded = load_le32(sizes + 4);
    if (points_ > std::numeric_limits<std::uint32_t>::max() / stride_ || expanded != points_ * stride_) {
      const bool fits = points_ <= std::numeric_limits<std::uint64_t>::max() / stride_;
      compressed_error("expands to " + std::to_string(expanded) + " bytes, but POINTS " + std::to_string(points_) +
                       " x " + std::to_string(stride_) + " bytes per point need " +
                       (fits ? std::to_string(points_ * stride_) : std::string("more than 2^64")));
    }
    if (points_ == 0) return;
    if (compressed > bytes_left()) {
      throw IoError(path_, "binary_compressed data truncated: " + std::to_string(bytes_left()) + " of " +
                               std::to_string(compressed) + " compressed bytes present");
    }
    // Checked before allocating: no LZF stream expands more than that, so a header that lies
    // about its sizes costs at most the file size, never the 4 GiB a u32 can claim.
    if (std::uint64_t{expanded} > std::uint64_t{compressed} * kLzfMaxExpansion) {
      compressed_error(std::to_string(compressed) + " compressed bytes cannot expand to " + std::to_string(expanded) +
                       " (LZF expands at most " + std::to_string(kLzfMaxExpansion) + " times)");
    }
    std::vector<std::uint8_t> packed(compressed);
    if (in_.read(packed.data(), compressed) != compressed) compressed_error("short read");
    std::vector<std::uint8_t> data(expanded);
    if (lzf_decompress(packed.data(), compressed, data.data(), expanded) != expanded) {
      compressed_error("LZF data is corrupt or does not expand to the " + std::to_string(expanded) + " bytes it declares");
    }
    builder_.reserve(static_cast<std::size_t>(points_));
    const auto n = static_cast<std::size_t>(points_);
    for (std::size_t i = 0; i < n; ++i) {
      for (const Field& f : fields_) {
        if (f.role == CloudField::kIgnore) continue;
        // A field's block starts at offset x points (the sum of the earlier fields' widths, each
        // for every point); this point's value is the i-th in it.
        const std::uint8_t* v = data.data() + f.offset * n + i * f.size;
        builder_.set(f.role, detail::load_scalar(f.scalar, v, false));
      }
      commit(i);
    }
  }

  [[noreturn]] void compressed_error(const std::string& what) {
    throw IoError(path_, "binary_compressed data: " + what);
  }

  void read_ascii() {
    // Each value takes at least two characters ("0 " or "0\n").
    builder_.reserve(static_cast<std::size_t>(std::min(points_, bytes_left() / (2 * values_per_point_))));
    std::string_view line;
    for (std::uint64_t i = 0; i < points_;) {
      const detail::LineStatus s = in_.next_line(line, kMaxHeaderLine);
      if (s == detail::LineStatus::kEnd) truncated(i);
      if (s == detail::LineStatus::kTooLong) throw IoError::at_line(path_, line_ + 1, "line longer than 64 KiB");
      ++line_;
      detail::split_blanks(line, tokens_);
      if (tokens_.empty()) continue;
      if (tokens_.size() != values_per_point_) {
        throw IoError::at_line(path_, line_,
                               "point " + std::to_string(i) + ": " + std::to_string(tokens_.size()) +
                                   " values, the header declares " + std::to_string(values_per_point_));
      }
      std::size_t t = 0;
      for (const Field& f : fields_) {
        if (f.role != CloudField::kIgnore) {
          double d = 0;
          if (!detail::parse_double(tokens_[t], d)) {
            throw IoError::at_line(path_, line_,
                                   "point " + std::to_string(i) + ": field '" + f.name +
                                       "': " + detail::quoted(tokens_[t]) + " is not a number");
          }
          builder_.set(f.role, d);
        }
        t += static_cast<std::size_t>(f.count);
      }
      commit(i);
      ++i;
    }
  }

  std::vector<Field> fields_;
  std::size_t stride_ = 0;
  std::size_t values_per_point_ = 0;
  std::uint64_t points_ = 0;
  bool binary_ = false;
  bool compressed_ = false;
};

}  // namespace

PointCloud read_pcd(const std::string& path) { return PcdReader(path).read(); }

}  // namespace armap::io
