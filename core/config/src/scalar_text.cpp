#include "scalar_text.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <system_error>

namespace armap::config::detail {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

bool is_hex_digit(char c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }

char to_lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

bool equals_ignore_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (to_lower(a[i]) != to_lower(b[i])) return false;
  }
  return true;
}

// Words a YAML 1.1 or 1.2 reader turns into null or a boolean when written plain.
bool is_reserved_word(std::string_view text) {
  static constexpr std::array<std::string_view, 11> kWords = {"~",  "null", "true", "false", "yes", "no",
                                                              "on", "off",  "y",    "n",     "nan"};
  for (std::string_view word : kWords) {
    if (equals_ignore_case(text, word)) return true;
  }
  return false;
}

// Characters that never need quoting anywhere in a plain scalar (no ':', '#', ',', brackets...).
bool is_plain_safe(char c) {
  return is_digit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == '-' || c == '.' ||
         c == '/' || c == '+';
}

// Shortest round-trip text of `value` with `precision` significant digits (0 = shortest exact).
std::string to_chars_text(double value, int precision) {
  std::array<char, 64> buf{};
  const auto result =
      precision > 0 ? std::to_chars(buf.data(), buf.data() + buf.size(), value, std::chars_format::general, precision)
                    : std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return {buf.data(), result.ptr};
}

std::string to_chars_text_fixed(double value) {
  std::array<char, 400> buf{};
  const auto result = std::to_chars(buf.data(), buf.data() + buf.size(), value, std::chars_format::fixed);
  return {buf.data(), result.ptr};
}

}  // namespace

std::optional<std::int64_t> parse_int(std::string_view text) {
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    const std::string_view digits = text.substr(2);
    for (char c : digits) {
      if (!is_hex_digit(c)) return std::nullopt;
    }
    std::uint64_t value = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value, 16);
    if (ec != std::errc() || ptr != digits.data() + digits.size() || value > INT64_MAX) return std::nullopt;
    return static_cast<std::int64_t>(value);
  }
  std::string_view digits = text;
  if (!digits.empty() && (digits[0] == '+' || digits[0] == '-')) digits.remove_prefix(1);
  if (digits.empty()) return std::nullopt;
  for (char c : digits) {
    if (!is_digit(c)) return std::nullopt;
  }
  if (digits.size() > 1 && digits[0] == '0') return std::nullopt;  // "010": octal to some readers
  // from_chars takes a '-' but not a '+', so parse the digits and apply the sign ourselves.
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || ptr != digits.data() + digits.size()) return std::nullopt;
  return text[0] == '-' ? -value : value;
}

std::optional<double> parse_double(std::string_view text) {
  std::string_view body = text;
  if (!body.empty() && body[0] == '+') body.remove_prefix(1);
  bool any_digit = false;
  for (char c : body) {
    // This set keeps out "inf", "nan", ".inf" and hex floats, which from_chars would accept.
    if (!is_digit(c) && c != '.' && c != 'e' && c != 'E' && c != '-' && c != '+') return std::nullopt;
    any_digit = any_digit || is_digit(c);
  }
  if (!any_digit) return std::nullopt;
  double value = 0;
  const auto [ptr, ec] = std::from_chars(body.data(), body.data() + body.size(), value);
  if (ec != std::errc() || ptr != body.data() + body.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string format_double(double value) {
  if (value == 0.0) return "0.0";  // -0.0 (e.g. from asin) reads back equal and is just noise in a file
  // Plain decimals where people read them ("-0.0005", "150.0"), exponents only for the extremes;
  // both forms are the shortest text that reads back to the same double.
  const double magnitude = std::abs(value);
  std::string text = (magnitude == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15)) ? to_chars_text_fixed(value)
                                                                                   : to_chars_text(value, 0);
  const std::size_t e = text.find('e');
  const std::string_view mantissa = std::string_view(text).substr(0, e);
  if (mantissa.find('.') == std::string_view::npos) {
    text.insert(e == std::string::npos ? text.size() : e, ".0");
  }
  return text;
}

std::string format_number(double value) { return to_chars_text(value, 0); }

std::string format_hex(std::uint64_t value, int min_digits, bool upper_case) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), upper_case ? "0x%0*llX" : "0x%0*llx", min_digits,
                static_cast<unsigned long long>(value));
  return buf.data();
}

std::string format_string(std::string_view text) {
  bool plain = !text.empty() && !is_reserved_word(text) && !parse_int(text) && !parse_double(text) &&
               (is_digit(text[0]) || (text[0] >= 'a' && text[0] <= 'z') || (text[0] >= 'A' && text[0] <= 'Z') ||
                text[0] == '_' || text[0] == '/');
  for (char c : text) plain = plain && is_plain_safe(c);
  if (plain) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (byte < 0x20 || byte == 0x7F) {
      std::array<char, 8> esc{};
      std::snprintf(esc.data(), esc.size(), "\\x%02X", static_cast<unsigned>(byte));
      quoted += esc.data();
    } else {
      quoted += c;  // UTF-8 passes through; YAML files are UTF-8
    }
  }
  quoted += '"';
  return quoted;
}

double deg_to_rad(double degrees) { return degrees * (std::numbers::pi / 180.0); }

double rad_to_deg(double radians) { return radians * (180.0 / std::numbers::pi); }

std::string format_degrees(double radians) {
  const double degrees = rad_to_deg(radians);
  // Fewest significant digits first: a nominal 25 deg comes out as "25.0".
  for (int precision = 1; precision <= 17; ++precision) {
    const std::optional<double> candidate = parse_double(to_chars_text(degrees, precision));
    if (candidate && deg_to_rad(*candidate) == radians) return format_double(*candidate);
  }
  // rad_to_deg(deg_to_rad(d)) can miss d by an ulp or two; a neighbour then maps back exactly. In
  // some binades degrees are coarser than radians, so an angle that never came from a file may have
  // no exact preimage: take the closest (one ulp off).
  double best = degrees;
  double best_error = std::abs(deg_to_rad(degrees) - radians);
  double up = degrees, down = degrees;
  for (int step = 0; step < 8 && best_error > 0.0; ++step) {
    up = std::nextafter(up, HUGE_VAL);
    down = std::nextafter(down, -HUGE_VAL);
    for (double candidate : {up, down}) {
      const double error = std::abs(deg_to_rad(candidate) - radians);
      if (error < best_error) {
        best = candidate;
        best_error = error;
      }
    }
  }
  return format_double(best);
}

}  // namespace armap::config::detail
