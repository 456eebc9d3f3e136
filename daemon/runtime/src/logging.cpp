#include "armap/daemon/logging.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <utility>

namespace armap::daemon {
namespace {

// "%*" in a pattern: the sd-daemon priority prefix of the message's level, "<4>".
class SdPriorityFlag final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& message, const std::tm& /*time*/, spdlog::memory_buf_t& out) override {
    const std::array<char, 3> prefix{'<', static_cast<char>('0' + sd_priority(message.level)), '>'};
    out.append(prefix.data(), prefix.data() + prefix.size());
  }
  std::unique_ptr<spdlog::custom_flag_formatter> clone() const override { return std::make_unique<SdPriorityFlag>(); }
};

std::unique_ptr<spdlog::formatter> journal_formatter() {
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<SdPriorityFlag>('*').set_pattern("%*%v");
  return formatter;
}

spdlog::sink_ptr make_sink(LogStyle style) {
  switch (style) {
    case LogStyle::kJournal: {
      auto sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
      sink->set_formatter(journal_formatter());
      return sink;
    }
    case LogStyle::kTerminal: {
      // Colour always: the caller has decided stderr is a terminal (or asked for this style).
      auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>(spdlog::color_mode::always);
      sink->set_pattern("%H:%M:%S.%e %n %^%l%$: %v");
      return sink;
    }
    case LogStyle::kPlain:
      break;
  }
  auto sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  sink->set_pattern("%Y-%m-%d %H:%M:%S.%e %n %l: %v");
  return sink;
}

bool has_env(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0';
}

}  // namespace

LogStyle choose_log_style(bool run_by_systemd, bool stderr_is_terminal) {
  if (run_by_systemd) return LogStyle::kJournal;
  return stderr_is_terminal ? LogStyle::kTerminal : LogStyle::kPlain;
}

LogStyle detect_log_style() {
  // JOURNAL_STREAM: stderr goes to the journal (systemd.exec(5)); INVOCATION_ID: started by
  // systemd at all, whose default StandardError= is the journal too.
  return choose_log_style(has_env("JOURNAL_STREAM") || has_env("INVOCATION_ID"), ::isatty(STDERR_FILENO) == 1);
}

std::shared_ptr<spdlog::logger> init_logging(const LogOptions& options) {
  auto logger = std::make_shared<spdlog::logger>(options.program, make_sink(options.style.value_or(detect_log_style())));
  logger->set_level(options.level);
  spdlog::set_default_logger(logger);
  return logger;
}

std::optional<spdlog::level::level_enum> parse_log_level(std::string_view text) {
  using spdlog::level::level_enum;
  constexpr std::array<std::pair<std::string_view, level_enum>, 9> kWords{{
      {"trace", level_enum::trace},
      {"debug", level_enum::debug},
      {"info", level_enum::info},
      {"warning", level_enum::warn},
      {"warn", level_enum::warn},
      {"error", level_enum::err},
      {"err", level_enum::err},
      {"critical", level_enum::critical},
      {"off", level_enum::off},
  }};
  for (const auto& [word, level] : kWords) {
    if (word == text) return level;
  }
  return std::nullopt;
}

std::string_view log_level_words() { return "trace, debug, info, warning, error, critical, off"; }

int sd_priority(spdlog::level::level_enum level) {
  switch (level) {
    case spdlog::level::critical:
      return 2;  // SD_CRIT
    case spdlog::level::err:
      return 3;  // SD_ERR
    case spdlog::level::warn:
      return 4;  // SD_WARNING
    case spdlog::level::info:
      return 6;  // SD_INFO
    case spdlog::level::debug:
    case spdlog::level::trace:
    case spdlog::level::off:
    case spdlog::level::n_levels:
      break;
  }
  return 7;  // SD_DEBUG
}

}  // namespace armap::daemon
