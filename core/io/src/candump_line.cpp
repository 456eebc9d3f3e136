#include "armap/io/candump_line.hpp"

#include <limits>
#include <stdexcept>

namespace armap::io {

namespace {

constexpr std::uint32_t kCanErrFlag = 0x20000000U;
constexpr std::uint32_t kEffMask = 0x1FFFFFFFU;
constexpr std::uint32_t kSffMask = 0x7FFU;
// SocketCAN interface names are at most IFNAMSIZ - 1 = 15 characters.
constexpr std::size_t kMaxInterfaceName = 15;
constexpr char kHexUpper[] = "0123456789ABCDEF";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

void append_hex(std::string& out, std::uint32_t v, int digits) {
  for (int i = digits - 1; i >= 0; --i) out.push_back(kHexUpper[(v >> (4 * i)) & 0xFU]);
}

void append_zero_padded(std::string& out, std::int64_t v, int width) {
  char buf[24];
  int n = 0;
  do {
    buf[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  for (int i = n; i < width; ++i) out.push_back('0');
  while (n > 0) out.push_back(buf[--n]);
}

bool fail(std::string* why, std::string reason) {
  if (why != nullptr) *why = std::move(reason);
  return false;
}

bool is_blank(char c) { return c == ' ' || c == '\t'; }

}  // namespace

void append_candump_line(std::string& out, const CanLogRecord& r) {
  if (r.host_ns < 0) throw std::invalid_argument("candump line: negative timestamp");
  if (r.interface.empty() || r.interface.size() > kMaxInterfaceName) {
    throw std::invalid_argument("candump line: interface name must have 1..15 characters");
  }
  for (char c : r.interface) {
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7F) {
      throw std::invalid_argument("candump line: interface name contains a blank or control character");
    }
  }
  if (r.dlc > 8) throw std::invalid_argument("candump line: dlc " + std::to_string(r.dlc) + " > 8");
  if (r.error_frame) {
    if (r.can_id > kEffMask) throw std::invalid_argument("candump line: error class wider than 29 bits");
  } else if (r.extended) {
    if (r.can_id > kEffMask) throw std::invalid_argument("candump line: extended id wider than 29 bits");
  } else if (r.can_id > kSffMask) {
    throw std::invalid_argument("candump line: standard id wider than 11 bits");
  }

  out.push_back('(');
  // candump prints the kernel's struct timeval: "%010ld.%06ld".
  append_zero_padded(out, r.host_ns / kNsPerSecond, 10);
  out.push_back('.');
  append_zero_padded(out, (r.host_ns % kNsPerSecond) / 1000, 6);
  out += ") ";
  out += r.interface;
  out.push_back(' ');
  if (r.error_frame) {
    append_hex(out, r.can_id | kCanErrFlag, 8);
  } else if (r.extended) {
    append_hex(out, r.can_id, 8);
  } else {
    append_hex(out, r.can_id, 3);
  }
  out.push_back('#');
  if (r.rtr && !r.error_frame) {
    out.push_back('R');
    if (r.dlc != 0) out.push_back(kHexUpper[r.dlc]);
    return;
  }
  for (std::size_t i = 0; i < r.dlc; ++i) {
    out.push_back(kHexUpper[r.data[i] >> 4]);
    out.push_back(kHexUpper[r.data[i] & 0xF]);
  }
}

std::string format_candump_line(const CanLogRecord& record) {
  std::string s;
  append_candump_line(s, record);
  return s;
}

bool parse_candump_line(std::string_view line, CanLogRecord& out, std::string* why) {
  while (!line.empty() && (line.back() == '\r' || is_blank(line.back()))) line.remove_suffix(1);
  if (line.empty()) return fail(why, "empty line (candump never writes one)");
  std::size_t i = 0;

  // (SECONDS.FRACTION)
  if (line[0] != '(') return fail(why, "expected '(' and a timestamp at the start of the line");
  ++i;
  std::int64_t sec = 0;
  const std::size_t sec_start = i;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9') {
    if (i - sec_start >= 10) return fail(why, "timestamp seconds have more than 10 digits");
    sec = sec * 10 + (line[i] - '0');
    ++i;
  }
  if (i == sec_start) return fail(why, "timestamp: expected digits after '('");
  // Host time is int64 nanoseconds: seconds past 9223372036 (the year 2262) do not fit.
  if (sec > std::numeric_limits<std::int64_t>::max() / kNsPerSecond - 1) {
    return fail(why, "timestamp seconds beyond 9223372035 (year 2262) do not fit int64 nanoseconds");
  }
  if (i >= line.size() || line[i] != '.') return fail(why, "timestamp: expected '.' after the seconds");
  ++i;
  std::int64_t frac_ns = 0;
  const std::size_t frac_start = i;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9') {
    if (i - frac_start >= 9) return fail(why, "timestamp fraction has more than 9 digits");
    frac_ns = frac_ns * 10 + (line[i] - '0');
    ++i;
  }
  const std::size_t frac_digits = i - frac_start;
  if (frac_digits == 0) return fail(why, "timestamp: expected digits after '.'");
  for (std::size_t k = frac_digits; k < 9; ++k) frac_ns *= 10;
  if (i >= line.size() || line[i] != ')') return fail(why, "timestamp: expected ')'");
  ++i;

  // interface
  if (i >= line.size() || !is_blank(line[i])) return fail(why, "expected a blank after the timestamp");
  while (i < line.size() && is_blank(line[i])) ++i;
  const std::size_t if_start = i;
  while (i < line.size() && !is_blank(line[i])) ++i;
  const std::string_view interface = line.substr(if_start, i - if_start);
  if (interface.empty()) return fail(why, "missing interface name and frame");
  if (interface.size() > kMaxInterfaceName) return fail(why, "interface name longer than 15 characters");
  if (interface.find('#') != std::string_view::npos) return fail(why, "missing interface name before the frame");
  for (char c : interface) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) return fail(why, "control character in the interface name");
  }
  while (i < line.size() && is_blank(line[i])) ++i;
  const std::size_t frame_start = i;
  while (i < line.size() && !is_blank(line[i])) ++i;
  const std::string_view frame = line.substr(frame_start, i - frame_start);
  if (frame.empty()) return fail(why, "missing frame after the interface name");
  while (i < line.size() && is_blank(line[i])) ++i;
  // Newer candump versions may append the direction ("R" received, "T" transmitted).
  const std::string_view rest = line.substr(i);
  if (!rest.empty() && rest != "R" && rest != "T") return fail(why, "unexpected text after the frame");

  // ID#DATA
  const std::size_t hash = frame.find('#');
  if (hash == std::string_view::npos) return fail(why, "frame has no '#' between id and data");
  if (hash != 3 && hash != 8) {
    return fail(why, "CAN id must have 3 (standard) or 8 (extended) hex digits, found " + std::to_string(hash));
  }
  std::uint32_t id = 0;
  for (std::size_t k = 0; k < hash; ++k) {
    const int v = hex_value(frame[k]);
    if (v < 0) return fail(why, std::string("bad hex digit '") + frame[k] + "' in CAN id");
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  CanLogRecord r;
  if (hash == 3) {
    if (id > kSffMask) return fail(why, "standard CAN id above 0x7FF");
  } else if ((id & kCanErrFlag) != 0) {
    if (id > (kCanErrFlag | kEffMask)) return fail(why, "CAN id above 0x3FFFFFFF (unknown flag bits)");
    r.error_frame = true;
    id &= kEffMask;
  } else {
    if (id > kEffMask) return fail(why, "extended CAN id above 0x1FFFFFFF (unknown flag bits)");
    r.extended = true;
  }
  r.can_id = id;

  std::string_view data = frame.substr(hash + 1);
  if (!data.empty() && data[0] == '#') {
    return fail(why, "CAN FD frame ('##') not supported: the rig's bus is classic CAN 2.0 with 8-byte frames");
  }
  if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    if (r.error_frame) return fail(why, "error frame with the RTR flag");
    r.rtr = true;
    if (data.size() > 2) return fail(why, "RTR frame: at most one DLC digit may follow 'R'");
    if (data.size() == 2) {
      const int v = hex_value(data[1]);
      if (v < 0 || v > 8) return fail(why, "RTR frame: DLC after 'R' must be a digit 0..8");
      r.dlc = static_cast<std::uint8_t>(v);
    }
  } else {
    std::size_t bytes = 0;
    std::size_t k = 0;
    while (k < data.size()) {
      if (data[k] == '.') {  // candump -l never writes separators, but cansend syntax allows them
        ++k;
        continue;
      }
      if (data[k] == '_') return fail(why, "raw DLC suffix '_' (len8_dlc) not supported");
      if (k + 1 >= data.size() || data[k + 1] == '.' || data[k + 1] == '_') {
        return fail(why, "odd number of hex digits in the data");
      }
      const int hi = hex_value(data[k]);
      const int lo = hex_value(data[k + 1]);
      if (hi < 0 || lo < 0) {
        return fail(why, std::string("bad hex digit '") + (hi < 0 ? data[k] : data[k + 1]) + "' in the data");
      }
      if (bytes == 8) return fail(why, "more than 8 data bytes (classic CAN)");
      r.data[bytes++] = static_cast<std::uint8_t>((hi << 4) | lo);
      k += 2;
    }
    r.dlc = static_cast<std::uint8_t>(bytes);
  }

  out.host_ns = sec * kNsPerSecond + frac_ns;
  out.interface.assign(interface);
  out.can_id = r.can_id;
  out.extended = r.extended;
  out.rtr = r.rtr;
  out.dlc = r.dlc;
  out.data = r.data;
  out.error_frame = r.error_frame;
  return true;
}

}  // namespace armap::io
