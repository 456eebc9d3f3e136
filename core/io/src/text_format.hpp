// Internal: small formatting helpers for error messages and text formats.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

namespace armap::io::detail {

// "0x0000abcd" with `digits` hex digits.
inline std::string hex(std::uint64_t v, int digits) {
  std::string s = "0x";
  for (int i = digits - 1; i >= 0; --i) s.push_back("0123456789abcdef"[(v >> (4 * i)) & 0xF]);
  return s;
}

// A text fragment quoted for an error message, cut and with control bytes escaped so a binary
// file fed to a text reader cannot flood or garble the terminal.
inline std::string quoted(std::string_view text, std::size_t max_len = 60) {
  std::string s = "'";
  for (std::size_t i = 0; i < text.size() && i < max_len; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      s.push_back(static_cast<char>(c));
    } else {
      s += "\\x";
      s.push_back("0123456789abcdef"[c >> 4]);
      s.push_back("0123456789abcdef"[c & 0xF]);
    }
  }
  if (text.size() > max_len) s += "...";
  s += "'";
  return s;
}

// Shortest text that parses back to exactly the same value (std::to_chars' guarantee).
template <typename T>
inline void append_shortest(std::string& out, T v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

inline void append_fixed(std::string& out, double v, int decimals) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (r.ec == std::errc()) {
    out.append(buf, r.ptr);
  } else {
    append_shortest(out, v);  // |v| too large for fixed notation in 64 chars: keep it exact anyway
  }
}

}  // namespace armap::io::detail
