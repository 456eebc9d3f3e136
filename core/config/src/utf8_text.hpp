// Where a text stops being UTF-8. YAML files are UTF-8 (YAML 1.2 §5.2); yaml-cpp passes other
// bytes through, and the rig text then fails far away (the manifest's JSON writer refuses it), so
// the loader checks the whole file first and names the line.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace armap::config::detail {

struct Utf8Problem {
  std::size_t offset = 0;  // byte offset of the first byte that is no valid UTF-8
  int line = 1;            // 1-based
  int column = 1;          // 1-based, in bytes
  std::uint8_t byte = 0;
};

// The first invalid, overlong, surrogate or out-of-range (> U+10FFFF) sequence, or a sequence cut
// off by the end; nullopt for valid UTF-8.
std::optional<Utf8Problem> first_invalid_utf8(std::string_view text);

}  // namespace armap::config::detail
