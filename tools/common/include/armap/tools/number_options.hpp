// Numeric options with stated ranges. CLI11's own conversion accepts octal and hex, wraps "-1"
// and clamps 2^64 to 2^64-1 without a word, and takes nan and inf; these options accept plain
// decimal numbers only, reject NaN and infinities, and say the range (and why it is that) when a
// value is outside it. Every failure is a CLI11 ValidationError, i.e. a usage error (exit 2).
#pragma once

#include <concepts>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

#include "armap/tools/cli11.hpp"

namespace armap::tools {

struct UintRange {
  std::uint64_t min = 0;
  std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  std::string why;  // appended to the out-of-range message, e.g. "a seed is a 64-bit unsigned integer"
};

struct RealRange {
  double min = -std::numeric_limits<double>::max();
  double max = std::numeric_limits<double>::max();
  bool min_exclusive = false;  // min < x instead of min <= x
  bool max_exclusive = false;
  std::string why;
};

// The parsers behind the options; they throw std::invalid_argument with the reason.
std::uint64_t parse_uint(std::string_view text, const UintRange& range);
double parse_real(std::string_view text, const RealRange& range);
// "1 .. 1000", "0 < x <= 3600": the range as the messages and --help show it.
std::string describe(const UintRange& range);
std::string describe(const RealRange& range);

// --names taking an unsigned integer in range, handed to `set`; default_text is what --help shows
// as the default.
CLI::Option* add_uint_option(CLI::App& app, const std::string& names, const std::function<void(std::uint64_t)>& set,
                             const std::string& default_text, const std::string& help, UintRange range);

// --names into an unsigned integer of any width (the range is cut to what T holds); target keeps
// its value, shown as the default, unless the option is given.
template <std::unsigned_integral T>
CLI::Option* add_uint_option(CLI::App& app, const std::string& names, T& target, const std::string& help,
                             UintRange range) {
  if (range.max > std::numeric_limits<T>::max()) range.max = std::numeric_limits<T>::max();
  return add_uint_option(
      app, names, [&target](std::uint64_t v) { target = static_cast<T>(v); }, std::to_string(target), help,
      std::move(range));
}

// --names taking a finite real number in range.
CLI::Option* add_real_option(CLI::App& app, const std::string& names, double& target, const std::string& help,
                             const RealRange& range);

}  // namespace armap::tools
