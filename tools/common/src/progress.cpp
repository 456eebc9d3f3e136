#include "armap/tools/progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace armap::tools {

namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// "12.3 sweeps/s", "1.2 k samples/s": three significant digits at most.
std::string rate_text(double per_s, std::string_view unit) {
  const char* prefix = "";
  if (per_s >= 1e6) {
    per_s *= 1e-6;
    prefix = "M ";
  } else if (per_s >= 1e4) {
    per_s *= 1e-3;
    prefix = "k ";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, per_s >= 100 ? "%.0f %s" : "%.1f %s", per_s, prefix);
  return buf + std::string(unit) + "/s";
}

}  // namespace

ProgressStyle stderr_progress_style(bool quiet) {
  ProgressStyle s;
  s.enabled = !quiet;
  s.terminal = ::isatty(STDERR_FILENO) == 1;
  winsize ws{};
  if (s.terminal && ::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 40) s.width = ws.ws_col;
  return s;
}

ProgressReporter::ProgressReporter(std::string tool, bool quiet)
    : ProgressReporter(std::move(tool), stderr_progress_style(quiet), stderr, steady_seconds) {}

ProgressReporter::ProgressReporter(std::string tool, const ProgressStyle& style, std::FILE* out, Clock clock)
    : tool_(std::move(tool)), style_(style), out_(out), clock_(std::move(clock)) {
  start_s_ = stage_start_s_ = last_print_s_ = clock_();
}

ProgressReporter::~ProgressReporter() {
  // Unwinding past an unfinished bar: end its line so the error message starts on its own.
  if (style_.enabled && style_.terminal && drawn_ && !finished_) std::fputc('\n', out_);
}

std::string ProgressReporter::format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

std::string ProgressReporter::line(double fraction, bool for_terminal) const {
  const double now = clock_();
  const double elapsed = now - start_s_;
  const double in_stage = now - stage_start_s_;
  std::string rate = in_stage > 0.25 && amount_ > 0 ? rate_text(amount_ / in_stage, unit_) : "";
  // The ETA extrapolates the whole run's pace; before 1 % or 1 s there is no pace to speak of.
  const std::string eta =
      fraction >= 0.01 && elapsed >= 1.0 ? format_duration(elapsed * (1.0 - fraction) / fraction) : "-:--";
  char pct[16];
  std::snprintf(pct, sizeof pct, "%3d %%", static_cast<int>(std::floor(100.0 * fraction)));
  const std::string detail = detail_.empty() ? "" : "  " + detail_;
  if (!for_terminal) {
    std::string s = tool_ + ": " + pct + "  " + stage_;
    if (!rate.empty()) s += "  " + rate;
    return s + "  elapsed " + format_duration(elapsed) + "  ETA " + eta + detail;
  }
  // The bar takes what the figures leave, the detail what the bar leaves (cut at the edge).
  const std::string tail = std::string(pct) + "  " + stage_ + (rate.empty() ? "" : "  " + rate) + "  ETA " + eta;
  const int bar_cells = std::clamp(style_.width - static_cast<int>(tool_.size() + tail.size()) - 5, 10, 40);
  const int full = static_cast<int>(std::floor(fraction * bar_cells));
  std::string s = tool_ + " [" + std::string(static_cast<std::size_t>(full), '#') +
                  std::string(static_cast<std::size_t>(bar_cells - full), '.') + "] " + tail + detail;
  if (static_cast<int>(s.size()) > style_.width - 1) s.resize(static_cast<std::size_t>(style_.width - 1));
  return s;
}

void ProgressReporter::draw(double now) {
  if (style_.terminal) {
    // \r and erase to the end of the line: a shorter line leaves nothing of the longer one.
    std::fprintf(out_, "\r%s\x1b[K", line(fraction_, true).c_str());
  } else {
    std::fprintf(out_, "%s\n", line(fraction_, false).c_str());
  }
  std::fflush(out_);
  last_print_s_ = now;
  drawn_ = true;
}

void ProgressReporter::update(double fraction, std::string_view stage, double amount, std::string_view unit,
                              std::string_view detail) {
  if (!style_.enabled || finished_) return;
  const double now = clock_();
  if (stage != stage_) {
    stage_ = stage;
    stage_start_s_ = now;
  }
  amount_ = amount;
  fraction_ = std::clamp(fraction, 0.0, 1.0);
  const double interval = style_.terminal ? style_.redraw_interval_s : style_.log_interval_s;
  if (now - last_print_s_ < interval) return;  // cheap enough to call for every record
  unit_ = unit;
  detail_ = detail;
  draw(now);
}

void ProgressReporter::finish() {
  if (!style_.enabled || finished_) return;
  finished_ = true;
  fraction_ = 1.0;
  const double elapsed = clock_() - start_s_;
  if (style_.terminal) {
    stage_ = "done";
    std::fprintf(out_, "\r%s\x1b[K\n", line(1.0, true).c_str());
  } else {
    std::fprintf(out_, "%s: done in %s\n", tool_.c_str(), format_duration(elapsed).c_str());
  }
  std::fflush(out_);
}

}  // namespace armap::tools
