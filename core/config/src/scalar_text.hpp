// Strict conversions between YAML scalar text and C++ values, shared by the loader and the emitter.
//
// yaml-cpp's own as<int>() lets the C++ stream guess the base, so "010" silently becomes 8 and
// "1e3" fails for ints; the rig file is hand-edited, so the loader accepts exactly decimal or 0x-hex
// integers and finite decimal floats, and the emitter writes only text these functions read back to
// the same bits.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace armap::config::detail {

// "-12", "+7", "0x1F", "0X1f". Leading zeros in decimals ("010") are refused: octal or decimal?
std::optional<std::int64_t> parse_int(std::string_view text);
// A finite decimal floating-point number ("0.4", "-15", "1.5e-3"); "inf" and "nan" are refused.
std::optional<double> parse_double(std::string_view text);

// Shortest text that parse_double() reads back to exactly `value`, always with a '.' so that
// YAML 1.1 readers (PyYAML) type it as a float too: 25 -> "25.0", 1e-5 -> "1.0e-05".
std::string format_double(double value);
// Shortest text of `value` for messages ("25", "0.4"); not necessarily a YAML float.
std::string format_number(double value);
// `value` in hex with at least `min_digits` digits: format_hex(0x80, 3) -> "0x080".
std::string format_hex(std::uint64_t value, int min_digits, bool upper_case = true);
// `text` as a YAML scalar: plain when that is unambiguous, double-quoted otherwise.
std::string format_string(std::string_view text);

// The one degree <-> radian conversion of the rig file; the emitter relies on it being the same
// expression on both sides to make angle round trips exact.
double deg_to_rad(double degrees);
double rad_to_deg(double radians);
// Shortest text of an angle in degrees whose deg_to_rad(parse_double(text)) == `radians` exactly,
// so "25.0" is written rather than "25.000000000000004" and the round trip loses no bits. That is
// always possible for angles that were read from a file (they are deg_to_rad of something); for
// other radian values degrees can be the coarser grid, and the result is then one ulp off.
std::string format_degrees(double radians);

}  // namespace armap::config::detail
