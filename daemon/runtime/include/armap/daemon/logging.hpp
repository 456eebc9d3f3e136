// The daemon's log lines, on spdlog (Debian's shared libspdlog): one default logger writing to
// stderr in the style that fits where stderr goes.
//
// - Run by systemd (JOURNAL_STREAM or INVOCATION_ID set): each line starts with the sd-daemon
//   priority prefix ("<3>" error ... "<7>" debug, sd-daemon(3)) and carries no time and no colour;
//   journald reads the prefix as the entry's PRIORITY and stamps the time itself.
// - stderr on a terminal: time, coloured level.
// - Otherwise (a pipe, a file): date, time, program and level in plain text.
//
// Hot paths never log: a receive or decode thread increments counters (RingCounters, its own
// stats) and a slow health thread reports them, rate-limited where a condition repeats
// (RateLimitedLogger). spdlog formats and writes in the calling thread, under a mutex.
#pragma once

#include <spdlog/spdlog.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace armap::daemon {

enum class LogStyle {
  kJournal,   // "<6>message"
  kTerminal,  // "12:34:56.789 armapd info: message", level coloured
  kPlain,     // "2024-05-01 12:34:56.789 armapd info: message"
};

struct LogOptions {
  std::string program = "armapd";  // the logger's name, shown by the terminal and plain styles
  spdlog::level::level_enum level = spdlog::level::info;  // from --log-level (parse_log_level)
  std::optional<LogStyle> style;  // unset: detect_log_style()
};

// The style for a process run by systemd or not, with stderr on a terminal or not.
LogStyle choose_log_style(bool run_by_systemd, bool stderr_is_terminal);

// choose_log_style from this process's environment (JOURNAL_STREAM, INVOCATION_ID) and stderr.
LogStyle detect_log_style();

// Replaces spdlog's default logger with one on stderr in the options' style and level, and
// returns it. Call once, before the threads start.
std::shared_ptr<spdlog::logger> init_logging(const LogOptions& options);

// "trace", "debug", "info", "warning" (or "warn"), "error" (or "err"), "critical", "off";
// nullopt for anything else (spdlog's own from_str maps unknown words to "off").
std::optional<spdlog::level::level_enum> parse_log_level(std::string_view text);

// The words parse_log_level takes, for --help: "trace, debug, info, warning, error, critical, off".
std::string_view log_level_words();

// The sd-daemon(3) priority of a spdlog level: critical 2, error 3, warning 4, info 6, debug and
// trace 7.
int sd_priority(spdlog::level::level_enum level);

}  // namespace armap::daemon
