// One line of a can-utils `candump -l` log, the form can.log takes in a capture bundle:
//   (1700000000.123456) can0 080#0011223344556677
// Written byte for byte as candump 2020.11 writes it (10-digit zero-padded seconds, 6-digit
// microseconds, 3 or 8 uppercase hex id digits, uppercase data, RTR as "R" plus the DLC digit
// when it is not 0), so canplayer, log2asc and python-can read our files.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "armap/types/time.hpp"

namespace armap::io {

struct CanLogRecord {
  HostNs host_ns = 0;  // the log keeps microseconds; finer digits are dropped (floored) on writing
  std::string interface;
  std::uint32_t can_id = 0;  // 11 or 29 bits, without SocketCAN's flag bits
  bool extended = false;
  bool rtr = false;
  std::uint8_t dlc = 0;  // 0..8; data bytes beyond dlc are zero after parsing
  std::array<std::uint8_t, 8> data{};
  // SocketCAN error frame (CAN_ERR_FLAG): can_id holds the error class bits; candump prints them as
  // an 8-digit id with 0x20000000 set. Parsed so a log with bus errors reads; the rig does not use it.
  bool error_frame = false;
};

// The line without its '\n'. Throws std::invalid_argument for a record candump could not have
// written (negative time, id too wide for its kind, dlc > 8, empty or blank-containing interface).
std::string format_candump_line(const CanLogRecord& record);
// The same, appended to `out` (the writer reuses one buffer).
void append_candump_line(std::string& out, const CanLogRecord& record);

// Parses one line (without '\n'; a trailing '\r' is tolerated). On failure returns false, leaves
// `out` unchanged and says why in *why (if not null). CAN FD lines ("123##1...") are rejected with
// a clear reason: the rig's bus is classic CAN 2.0 and the record holds 8 data bytes.
bool parse_candump_line(std::string_view line, CanLogRecord& out, std::string* why);

}  // namespace armap::io
