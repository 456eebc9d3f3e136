#include "watch_command.hpp"

#include <signal.h>
#include <time.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <vector>

#include "armap/daemon/dds/fields.hpp"
#include "armap/daemon/dds/pad_client.hpp"
#include "state_json.hpp"
#include "watch_view.hpp"

namespace armap::tools::pad {

namespace dds = daemon::dds;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<bool> g_interrupted{false};

void on_interrupt(int) { g_interrupted = true; }

std::int64_t realtime_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

constexpr std::chrono::milliseconds kRedrawPeriod{200};
constexpr double kSilentAfterS = 3.0;

// Folds the poses and previews that arrived into the model and returns the states (line mode
// prints each; the screen shows the newest).
std::vector<dds::Sample<armap_msg_DaemonState>> absorb(dds::PadClient& client, WatchModel& m,
                                                       Clock::time_point& state_at, bool json_lines) {
  std::vector<dds::Sample<armap_msg_DaemonState>> states;
  client.take_states(states);
  if (!states.empty()) state_at = Clock::now();
  std::vector<dds::Sample<armap_msg_PoseSample>> poses;
  client.take_poses(poses);
  for (const auto& p : poses) {
    if (json_lines) {  // the pose's health and latency, for scripts that follow them (the soak)
      const nlohmann::json j = {{"pose", {{"sweep", p->sweep}, {"tst_us", p->tst_us}, {"latency_ms", p->latency_ms}}},
                                {"received_host_ns", realtime_ns()}};
      std::printf("%s\n", j.dump().c_str());
    }
    m.sketch.add_position(p->position[0], p->position[1]);
    m.pose = *p;
    ++m.poses;
  }
  std::vector<dds::Sample<armap_msg_MapPreview>> previews;
  client.take_previews(previews);
  for (const auto& p : previews) {
    if (m.last_preview_seq != 0 && p->seq > m.last_preview_seq + 1) m.previews_missed += p->seq - m.last_preview_seq - 1;
    m.last_preview_seq = p->seq;
    m.sketch.add_points(dds::view_sequence(p->xyz));
    ++m.previews;
  }
  m.daemons = client.daemons();
  return states;
}

}  // namespace

ExitCode run_watch(const PadConnection& connection, const WatchOptions& options) {
  dds::PadClient client = connection.client(false);
  const bool screen = !options.force_lines && !options.json_lines && ::isatty(STDOUT_FILENO) == 1;
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);

  const std::string rig_label = connection.rig_name.empty() ? "(any)" : connection.rig_name;
  const Clock::time_point start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.duration_s));
  WatchModel model;
  Clock::time_point state_at = start;
  Clock::time_point next_redraw = start;
  bool silence_reported = false;
  if (screen) std::fputs("\x1b[?25l", stdout);  // hide the cursor while redrawing
  while (!g_interrupted && (options.duration_s <= 0 || Clock::now() < end)) {
    client.wait_for_data(screen ? std::max(Clock::duration::zero(), next_redraw - Clock::now()) : kRedrawPeriod);
    std::vector<dds::Sample<armap_msg_DaemonState>> states = absorb(client, model, state_at, options.json_lines);
    if (!screen) {
      for (const auto& s : states) {
        if (options.json_lines) {
          nlohmann::json j = state_json(*s);
          j["received_host_ns"] = realtime_ns();
          std::printf("%s\n", j.dump().c_str());
        } else {
          std::printf("%s\n", state_line(*s).c_str());
        }
      }
    }
    if (!states.empty()) model.state = std::move(states.back());
    model.state_age_s = std::chrono::duration<double>(Clock::now() - state_at).count();
    if (!screen) {
      if (!states.empty()) silence_reported = false;
      if (model.state && model.state_age_s > kSilentAfterS && !silence_reported) {
        if (options.json_lines) {
          std::printf("{\"no_state_for_s\": %.1f}\n", model.state_age_s);
        } else {
          std::printf("no state for %.0f s (daemon gone or link down?)\n", model.state_age_s);
        }
        silence_reported = true;
      }
      std::fflush(stdout);
      continue;
    }
    if (Clock::now() < next_redraw) continue;
    next_redraw = Clock::now() + kRedrawPeriod;
    ScreenStyle style;
    winsize size{};
    if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 10 && size.ws_row > 30) {
      style.sketch_cols = std::min(120, size.ws_col - 2);
      style.sketch_rows = std::min(48, static_cast<int>(size.ws_row) - 22);
    }
    // Home, the screen, then clear whatever an older, longer screen left beside and below it.
    std::string text;
    for (const char c : render_screen(model, rig_label, connection.domain, style)) {
      text += c == '\n' ? std::string("\x1b[K\n") : std::string(1, c);  // each line clears its old tail
    }
    std::fputs("\x1b[H", stdout);
    std::fputs(text.c_str(), stdout);
    std::fputs("\x1b[J", stdout);
    std::fflush(stdout);
  }
  if (screen) std::fputs("\x1b[?25h\n", stdout);
  std::fflush(stdout);
  return ExitCode::kOk;
}

}  // namespace armap::tools::pad
