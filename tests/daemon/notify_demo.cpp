// daemon_notify_demo [--stall STAGE] [--skip-ready] [--skip-stopping]: a tiny daemon on Notifier
// and WatchdogGate, for fake_notify_manager.py's tests. Two stages ("decode", "record") beat every
// 20 ms; the main thread sends READY=1, then WATCHDOG=1 every watchdog_interval() while both beat,
// and STOPPING=1 on SIGTERM. The options break one rule each, so the manager's checks are seen to
// fail: --stall STAGE stops that stage's heartbeat after 300 ms, --skip-ready and --skip-stopping
// leave out that message.
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "armap/daemon/logging.hpp"
#include "armap/daemon/sd_notify.hpp"
#include "armap/daemon/spsc_ring.hpp"
#include "armap/daemon/watchdog_gate.hpp"

namespace {

using namespace std::chrono_literals;

struct Options {
  std::string stall;
  bool skip_ready = false;
  bool skip_stopping = false;
};

bool parse(int argc, char** argv, Options& options) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--stall" && i + 1 < argc) {
      options.stall = argv[++i];
    } else if (arg == "--skip-ready") {
      options.skip_ready = true;
    } else if (arg == "--skip-stopping") {
      options.skip_stopping = true;
    } else {
      return false;
    }
  }
  return true;
}

struct alignas(armap::daemon::kFalseSharingRange) Stage {
  std::string name;
  std::atomic<std::uint64_t> heartbeat{0};
};

void run_stage(Stage& stage, const Options& options, const std::atomic<bool>& stop) {
  const auto start = std::chrono::steady_clock::now();
  while (!stop.load(std::memory_order_relaxed)) {
    std::this_thread::sleep_for(20ms);
    const bool stalled = stage.name == options.stall && std::chrono::steady_clock::now() - start > 300ms;
    if (!stalled) stage.heartbeat.fetch_add(1, std::memory_order_relaxed);
  }
}

// Waits up to `timeout` for SIGTERM or SIGINT (blocked in every thread); true when one came.
bool wait_for_stop_signal(const sigset_t& signals, std::chrono::microseconds timeout) {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(timeout);
  const timespec wait{static_cast<time_t>(seconds.count()),
                      static_cast<long>(std::chrono::duration_cast<std::chrono::nanoseconds>(timeout - seconds).count())};
  for (;;) {
    if (::sigtimedwait(&signals, nullptr, &wait) >= 0) return true;
    if (errno != EINTR) return false;  // EAGAIN: the time is up
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!parse(argc, argv, options)) {
    std::fprintf(stderr, "notify_demo: usage: notify_demo [--stall STAGE] [--skip-ready] [--skip-stopping]\n");
    return 2;
  }
  armap::daemon::init_logging({"notify_demo", spdlog::level::info, std::nullopt});

  // Blocked before any thread starts, so every thread inherits the mask and only
  // sigtimedwait() below takes the signal.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  ::pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::vector<Stage> stages(2);
  stages[0].name = "decode";
  stages[1].name = "record";
  armap::daemon::WatchdogGate gate;
  for (const Stage& stage : stages) gate.watch(stage.name, stage.heartbeat);
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  for (Stage& stage : stages) threads.emplace_back(run_stage, std::ref(stage), std::cref(options), std::cref(stop));

  const armap::daemon::Notifier notifier;
  if (!options.skip_ready) notifier.ready();
  notifier.status("demo running");
  const std::chrono::microseconds interval = notifier.watchdog_interval().value_or(1s);
  spdlog::info("ready, watchdog every {} ms", interval.count() / 1000);

  while (!wait_for_stop_signal(signals, interval)) {
    if (gate.all_progressed()) {
      notifier.watchdog();
    } else {
      spdlog::warn("watchdog withheld: {} did not progress", gate.stalled_names());
    }
  }
  if (!options.skip_stopping) notifier.stopping();
  stop.store(true, std::memory_order_relaxed);
  for (std::thread& thread : threads) thread.join();
  spdlog::info("stopped");
  return 0;
}
