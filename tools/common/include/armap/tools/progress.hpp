// Progress of a long run on stderr, the same in every tool. On a terminal: one line redrawn in
// place, a bar with the percentage, the stage, its rate and the ETA of the whole run. Into a log or
// a pipe: a plain line every log_interval_s, and one when the run is done. Off with --quiet.
// The libraries never print: they report through a callback or are polled, and the tool feeds
// this reporter.
#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <string_view>

namespace armap::tools {

struct ProgressStyle {
  bool enabled = true;          // false: print nothing (--quiet)
  bool terminal = false;        // redraw a bar in place (else plain lines)
  int width = 80;               // terminal columns
  double redraw_interval_s = 0.2;
  double log_interval_s = 10.0;
};

// The style for stderr: enabled unless quiet, terminal when stderr is one (its width from the tty).
ProgressStyle stderr_progress_style(bool quiet);

class ProgressReporter {
 public:
  using Clock = std::function<double()>;  // monotonic seconds

  // tool: the prefix of every line ("armap-sim").
  ProgressReporter(std::string tool, bool quiet);
  // For tests: any stream, any style, any clock.
  ProgressReporter(std::string tool, const ProgressStyle& style, std::FILE* out, Clock clock);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // fraction: share of the whole run done, 0..1 (drives the bar and the ETA); stage: what runs now;
  // amount: how much of `unit` this stage has done so far (its rate is amount / time in the stage);
  // detail: figures worth a glance, shown at the end of the line ("41 tracking, 0 lost").
  void update(double fraction, std::string_view stage, double amount, std::string_view unit,
              std::string_view detail = {});
  // The run is over: the bar is drawn full and its line ended; a log gets a last line.
  void finish();

  // "0:41", "1:02:03": the clock format of the lines.
  static std::string format_duration(double seconds);

 private:
  std::string line(double fraction, bool for_terminal) const;
  void draw(double now);

  std::string tool_;
  ProgressStyle style_;
  std::FILE* out_;
  Clock clock_;
  double start_s_ = 0, stage_start_s_ = 0, last_print_s_ = 0;
  double fraction_ = 0, amount_ = 0;
  std::string stage_, unit_, detail_;
  bool drawn_ = false, finished_ = false;
};

}  // namespace armap::tools
