#include "armap/tools/number_options.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <system_error>

namespace armap::tools {

namespace {

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

// Shortest text that reads back to the same double ("0.02", "1e-06", "3600").
std::string real_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string out_of_range(std::string_view text, const std::string& range, const std::string& why) {
  return std::string(text) + " is out of range: expected " + range + (why.empty() ? "" : " (" + why + ")");
}

CLI::Option* finish(CLI::Option* opt, const std::string& type, const std::string& default_text) {
  opt->type_name(type);
  opt->default_str(default_text);
  opt->expected(1);
  return opt;
}

}  // namespace

std::string describe(const UintRange& range) { return std::to_string(range.min) + " .. " + std::to_string(range.max); }

std::string describe(const RealRange& range) {
  const bool has_min = range.min > -std::numeric_limits<double>::max();
  const bool has_max = range.max < std::numeric_limits<double>::max();
  std::string s;
  if (has_min) s += real_text(range.min) + (range.min_exclusive ? " < " : " <= ");
  s += "x";
  if (has_max) s += std::string(range.max_exclusive ? " < " : " <= ") + real_text(range.max);
  if (!has_min && !has_max) s = "a finite number";
  return s;
}

std::uint64_t parse_uint(std::string_view text, const UintRange& range) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v, 10);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != end) {
    throw std::invalid_argument("expected a whole number in decimal digits, got " + quoted(text));
  }
  if (ec == std::errc::result_out_of_range || v < range.min || v > range.max) {
    throw std::invalid_argument(out_of_range(text, describe(range), range.why));
  }
  return v;
}

double parse_real(std::string_view text, const RealRange& range) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != end) {
    throw std::invalid_argument("expected a number, got " + quoted(text));
  }
  // from_chars reads "nan" and "inf" (and overflows to out_of_range): neither is a usable value.
  if (ec == std::errc::result_out_of_range || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(text) + " is not a finite number");
  }
  const bool below = range.min_exclusive ? !(v > range.min) : !(v >= range.min);
  const bool above = range.max_exclusive ? !(v < range.max) : !(v <= range.max);
  if (below || above) throw std::invalid_argument(out_of_range(text, describe(range), range.why));
  return v;
}

CLI::Option* add_uint_option(CLI::App& app, const std::string& names, const std::function<void(std::uint64_t)>& set,
                             const std::string& default_text, const std::string& help, UintRange range) {
  CLI::Option* opt = app.add_option_function<std::string>(
      names, [set, range, names](const std::string& text) {
        try {
          set(parse_uint(text, range));
        } catch (const std::invalid_argument& e) {
          throw CLI::ValidationError(names.substr(names.rfind(',') + 1), e.what());
        }
      },
      help + " [" + describe(range) + "]");
  return finish(opt, "UINT", default_text);
}

CLI::Option* add_real_option(CLI::App& app, const std::string& names, double& target, const std::string& help,
                             const RealRange& range) {
  CLI::Option* opt = app.add_option_function<std::string>(
      names, [&target, range, names](const std::string& text) {
        try {
          target = parse_real(text, range);
        } catch (const std::invalid_argument& e) {
          throw CLI::ValidationError(names.substr(names.rfind(',') + 1), e.what());
        }
      },
      help + " [" + describe(range) + "]");
  return finish(opt, "NUM", real_text(target));
}

}  // namespace armap::tools
