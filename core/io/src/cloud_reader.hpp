// Internal: what the PLY and PCD readers share: the buffered file, the line count their errors
// cite, the tokens of the current line and the builder the points go to.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "armap/io/io_error.hpp"
#include "buffered_reader.hpp"
#include "cloud_fields.hpp"
#include "text_tokens.hpp"

namespace armap::io::detail {

class CloudFileReader {
 protected:
  // `point_noun` names a point in errors ("point", "vertex").
  CloudFileReader(const std::string& path, const char* point_noun)
      : path_(path), in_(FileHandle(path, FileHandle::Mode::kRead), std::size_t{1} << 20), point_noun_(point_noun) {}

  // Reads the file's size for bytes_left(); an empty file is no cloud at all.
  void start(std::string_view format) {
    file_size_ = in_.file().size();
    if (file_size_ == 0) throw IoError(path_, "empty file (not a " + std::string(format) + " file)");
  }

  [[noreturn]] void header_error(const std::string& what) { throw IoError::at_line(path_, line_, what); }

  std::uint64_t bytes_left() const { return file_size_ - std::min(file_size_, in_.offset()); }

  // Takes a header comment's words (after "#" or "comment"): the stamp comment the writers put
  // there ("armap stamp_tst_us N ...", cloud_writer.hpp) sets the cloud's stamp; any other comment
  // is ignored. A stamp comment without an integer is a header error.
  void header_comment(std::span<const std::string_view> words) {
    if (words.size() < 2 || words[0] != "armap" || words[1] != "stamp_tst_us") return;
    std::int64_t stamp = 0;
    if (words.size() < 3 || !parse_i64(words[2], stamp)) {
      header_error("expected 'armap stamp_tst_us <integer microseconds>' in the comment");
    }
    if (std::string why = builder_.set_stamp(stamp); !why.empty()) header_error(why);
  }

  // Appends the point whose values were set; `index` is its number in the file.
  void commit(std::uint64_t index) {
    if (std::string why = builder_.commit(); !why.empty()) {
      throw IoError(path_, std::string(point_noun_) + " " + std::to_string(index) + ": " + why);
    }
  }

  std::string path_;
  BufferedReader in_;
  std::vector<std::string_view> tokens_;
  CloudBuilder builder_;
  std::uint64_t line_ = 0;
  std::uint64_t file_size_ = 0;

 private:
  const char* point_noun_;
};

}  // namespace armap::io::detail
