#include <optional>
#include <string>
#include <vector>

#include "armap/io/ply.hpp"
#include "cloud_reader.hpp"
#include "scalar_type.hpp"
#include "text_format.hpp"
#include "text_tokens.hpp"

namespace armap::io {

namespace {

using detail::CloudField;
using detail::ScalarType;

constexpr std::size_t kMaxHeaderLine = 4096;

enum class Encoding { kAscii, kLittle, kBig };

struct Property {
  std::string name;
  ScalarType type = ScalarType::kF32;
  bool is_list = false;
  ScalarType count_type = ScalarType::kU8;
  CloudField field = CloudField::kIgnore;
  std::size_t offset = 0;  // within a fixed-size binary record
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  std::uint64_t line = 0;

  bool fixed_size() const {
    for (const Property& p : props) {
      if (p.is_list) return false;
    }
    return true;
  }
  std::size_t stride() const {
    std::size_t s = 0;
    for (const Property& p : props) s += detail::scalar_size(p.type);
    return s;
  }
};

std::optional<ScalarType> ply_type(std::string_view t) {
  for (const detail::PlyTypeName& n : detail::kPlyTypeNames) {
    if (t == n.name || t == n.alias) return n.type;
  }
  return std::nullopt;
}

class PlyReader : detail::CloudFileReader {
 public:
  explicit PlyReader(const std::string& path) : CloudFileReader(path, "vertex") {}

  PointCloud read() {
    read_header();
    std::size_t vertex = elements_.size();
    for (std::size_t i = 0; i < elements_.size(); ++i) {
      if (elements_[i].name == "vertex") {
        vertex = i;
        break;
      }
    }
    if (vertex == elements_.size()) throw IoError(path_, "no 'element vertex' in the header");
    Element& v = elements_[vertex];
    std::size_t offset = 0;
    for (Property& p : v.props) {
      p.offset = offset;
      offset += detail::scalar_size(p.type);
      if (p.is_list) continue;
      p.field = detail::cloud_field_for(p.name, detail::scalar_is_float(p.type));
      if (std::string why = builder_.declare(p.field, p.name, p.type == ScalarType::kF32); !why.empty()) {
        throw IoError::at_line(path_, v.line, "vertex " + why);
      }
    }
    if (std::string why = builder_.finish_declaration(); !why.empty()) {
      throw IoError::at_line(path_, v.line, "vertex element has " + why);
    }
    for (std::size_t i = 0; i < vertex; ++i) skip_element(elements_[i]);
    if (encoding_ == Encoding::kAscii) {
      read_ascii_vertices(v);
    } else {
      read_binary_vertices(v);
    }
    return builder_.take();  // elements after the vertices are not needed
  }

 private:
  void read_header() {
    start("PLY");
    std::string_view line;
    bool have_format = false;
    for (;;) {
      const detail::LineStatus status = in_.next_line(line, kMaxHeaderLine);
      if (status == detail::LineStatus::kTooLong) {
        throw IoError::at_line(path_, line_ + 1, "header line longer than 4096 bytes");
      }
      if (status != detail::LineStatus::kLine) {
        throw IoError::at_line(path_, line_ + 1, "file ends inside the header (no 'end_header')");
      }
      ++line_;
      detail::split_blanks(line, tokens_);
      if (line_ == 1) {
        if (tokens_.size() != 1 || tokens_[0] != "ply") {
          header_error("not a PLY file: first line is " + detail::quoted(line) + ", expected 'ply'");
        }
        continue;
      }
      if (tokens_.empty()) continue;
      const std::string_view key = tokens_[0];
      if (key == "comment") {
        header_comment(std::span(tokens_).subspan(1));
        continue;
      }
      if (key == "obj_info") continue;
      if (key == "end_header") break;
      if (key == "format") {
        if (tokens_.size() != 3) header_error("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
        if (tokens_[1] == "ascii") {
          encoding_ = Encoding::kAscii;
        } else if (tokens_[1] == "binary_little_endian") {
          encoding_ = Encoding::kLittle;
        } else if (tokens_[1] == "binary_big_endian") {
          encoding_ = Encoding::kBig;
        } else {
          header_error("unknown format " + detail::quoted(tokens_[1]));
        }
        if (tokens_[2].substr(0, 2) != "1.") header_error("unsupported PLY version " + detail::quoted(tokens_[2]));
        have_format = true;
      } else if (key == "element") {
        Element e;
        if (tokens_.size() != 3 || !detail::parse_u64(tokens_[2], e.count)) {
          header_error("expected 'element <name> <count>'");
        }
        e.name = tokens_[1];
        e.line = line_;
        elements_.push_back(std::move(e));
      } else if (key == "property") {
        if (elements_.empty()) header_error("property before any element");
        Property p;
        if (tokens_.size() == 5 && tokens_[1] == "list") {
          const auto count_type = ply_type(tokens_[2]);
          const auto item_type = ply_type(tokens_[3]);
          if (!count_type || detail::scalar_is_float(*count_type)) {
            header_error("list count type " + detail::quoted(tokens_[2]) + " is not an integer type");
          }
          if (!item_type) header_error("unknown property type " + detail::quoted(tokens_[3]));
          p.is_list = true;
          p.count_type = *count_type;
          p.type = *item_type;
          p.name = tokens_[4];
        } else if (tokens_.size() == 3) {
          const auto type = ply_type(tokens_[1]);
          if (!type) header_error("unknown property type " + detail::quoted(tokens_[1]));
          p.type = *type;
          p.name = tokens_[2];
        } else {
          header_error("expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
        }
        elements_.back().props.push_back(std::move(p));
      } else {
        header_error("unknown header keyword " + detail::quoted(key));
      }
    }
    if (!have_format) throw IoError::at_line(path_, line_, "header has no 'format' line");
  }

  [[noreturn]] void truncated(const Element& e, std::uint64_t complete) {
    const char* kind = encoding_ == Encoding::kAscii ? "ascii" : "binary";
    throw IoError(path_, std::string(kind) + " data of element '" + e.name +
                             "' truncated: " + std::to_string(complete) + " of " + std::to_string(e.count) + " " +
                             (e.name == "vertex" ? "vertices" : "elements") + " complete");
  }

  // Reads a binary list count; false at end of file.
  bool read_list_count(const Property& p, std::uint64_t& n) {
    std::uint8_t b[8];
    const std::size_t size = detail::scalar_size(p.count_type);
    if (in_.read(b, size) != size) return false;
    const double v = detail::load_scalar(p.count_type, b, encoding_ == Encoding::kBig);
    if (v < 0) throw IoError(path_, "at byte " + std::to_string(in_.offset() - size) + ": negative list length");
    n = static_cast<std::uint64_t>(v);
    return true;
  }

  // Reads one binary instance of a variable-size element; scalar values go to the builder.
  bool read_variable_instance(const Element& e, bool collect) {
    std::uint8_t b[8];
    for (const Property& p : e.props) {
      const std::size_t size = detail::scalar_size(p.type);
      if (p.is_list) {
        std::uint64_t n = 0;
        if (!read_list_count(p, n)) return false;
        if (n > bytes_left() / size) return false;
        if (in_.skip(n * size) != n * size) return false;
      } else {
        if (in_.read(b, size) != size) return false;
        if (collect && p.field != CloudField::kIgnore) {
          builder_.set(p.field, detail::load_scalar(p.type, b, encoding_ == Encoding::kBig));
        }
      }
    }
    return true;
  }

  void skip_element(const Element& e) {
    if (encoding_ == Encoding::kAscii) {
      std::string_view line;
      for (std::uint64_t i = 0; i < e.count;) {
        const detail::LineStatus s = in_.next_line(line, std::size_t{1} << 20);
        if (s == detail::LineStatus::kEnd) truncated(e, i);
        if (s == detail::LineStatus::kTooLong) throw IoError(path_, "element '" + e.name + "': line longer than 1 MiB");
        ++line_;
        if (!detail::trim(line).empty()) ++i;
      }
      return;
    }
    if (e.fixed_size()) {
      const std::size_t stride = e.stride();
      if (stride == 0) return;
      const std::uint64_t possible = bytes_left() / stride;
      if (e.count > possible) truncated(e, possible);
      in_.skip(e.count * stride);
      return;
    }
    for (std::uint64_t i = 0; i < e.count; ++i) {
      if (!read_variable_instance(e, false)) truncated(e, i);
    }
  }

  void read_binary_vertices(const Element& v) {
    const bool big = encoding_ == Encoding::kBig;
    if (!v.fixed_size()) {
      // Every vertex takes at least one byte, which bounds what a lying count can make us reserve.
      builder_.reserve(static_cast<std::size_t>(std::min(v.count, bytes_left())));
      for (std::uint64_t i = 0; i < v.count; ++i) {
        if (!read_variable_instance(v, true)) truncated(v, i);
        commit(i);
      }
      return;
    }
    const std::size_t stride = v.stride();
    const std::uint64_t possible = bytes_left() / stride;
    // Checked before anything is allocated, so a header claiming 2^60 vertices costs nothing.
    if (v.count > possible) truncated(v, possible);
    if (v.count == 0) return;
    builder_.reserve(static_cast<std::size_t>(v.count));
    std::vector<std::uint8_t> record(stride);  // no larger than the file, checked above
    for (std::uint64_t i = 0; i < v.count; ++i) {
      if (in_.read(record.data(), stride) != stride) truncated(v, i);
      for (const Property& p : v.props) {
        if (p.field != CloudField::kIgnore)
          builder_.set(p.field, detail::load_scalar(p.type, record.data() + p.offset, big));
      }
      commit(i);
    }
  }

  void read_ascii_vertices(const Element& v) {
    // A vertex line has at least "0 0 0\n".
    builder_.reserve(static_cast<std::size_t>(std::min(v.count, bytes_left() / 6)));
    std::string_view line;
    for (std::uint64_t i = 0; i < v.count;) {
      const detail::LineStatus s = in_.next_line(line, std::size_t{1} << 20);
      if (s == detail::LineStatus::kEnd) truncated(v, i);
      if (s == detail::LineStatus::kTooLong) throw IoError::at_line(path_, line_ + 1, "line longer than 1 MiB");
      ++line_;
      detail::split_blanks(line, tokens_);
      if (tokens_.empty()) continue;
      std::size_t t = 0;
      auto value = [&](const Property& p) {
        if (t >= tokens_.size()) {
          throw IoError::at_line(path_, line_,
                                 "vertex " + std::to_string(i) + ": fewer values than the header's properties");
        }
        double d = 0;
        if (!detail::parse_double(tokens_[t], d)) {
          throw IoError::at_line(path_, line_,
                                 "vertex " + std::to_string(i) + ": property '" + p.name +
                                     "': " + detail::quoted(tokens_[t]) + " is not a number");
        }
        ++t;
        return d;
      };
      for (const Property& p : v.props) {
        if (p.is_list) {
          const double n = value(p);
          if (!(n >= 0) || n != static_cast<double>(static_cast<std::uint64_t>(n))) {
            throw IoError::at_line(path_, line_, "vertex " + std::to_string(i) + ": bad list length");
          }
          for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(n); ++k) value(p);
        } else {
          const double d = value(p);
          if (p.field != CloudField::kIgnore) builder_.set(p.field, d);
        }
      }
      if (t != tokens_.size()) {
        throw IoError::at_line(path_, line_,
                               "vertex " + std::to_string(i) + ": more values than the header's properties");
      }
      commit(i);
      ++i;
    }
  }

  std::vector<Element> elements_;
  Encoding encoding_ = Encoding::kAscii;
};

}  // namespace

PointCloud read_ply(const std::string& path) { return PlyReader(path).read(); }

}  // namespace armap::io
