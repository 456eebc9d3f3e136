// armapd: the backpack's acquisition daemon (docs/daemon.md). Opens the rig's sensors, runs the
// online odometry, records capture bundles on the pad's command (or at once with --record) and
// publishes state and poses over DDS. Run by systemd (systemd/armapd.service, Type=notify).
//   armapd [--rig FILE] [--record DIR] [--pose-log FILE] [--log-level LEVEL] [--no-dds]
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>

#include <spdlog/spdlog.h>

#include "armap/config/rig_config.hpp"
#include "armap/config/shipped_files.hpp"
#include "armap/daemon/dds/security.hpp"
#include "armap/daemon/logging.hpp"
#include "armap/daemon/rate_limited_logger.hpp"
#include "armap/daemon/recorder_stage.hpp"
#include "armap/daemon/sd_notify.hpp"
#include "armap/daemon/thread_setup.hpp"
#include "armap/tools/build_version.hpp"
#include "armap/tools/tool_cli.hpp"
#include "daemon.hpp"

namespace {

using namespace armap;
using armap::daemon::NoticeLevel;

spdlog::level::level_enum spdlog_level(NoticeLevel level) {
  switch (level) {
    case NoticeLevel::kDebug:
      return spdlog::level::debug;
    case NoticeLevel::kInfo:
      return spdlog::level::info;
    case NoticeLevel::kWarning:
      return spdlog::level::warn;
    case NoticeLevel::kError:
      break;
  }
  return spdlog::level::err;
}

// A warning's condition: its text without the numbers, so "next try in 200 ms" repeats "next try
// in 100 ms". Repeats of a condition within 10 s are counted and said with the next line of it;
// information (a session started or closed) is never held back.
std::string notice_key(const std::string& text) {
  std::string key;
  for (char c : text) {
    if (c < '0' || c > '9') key += c;
  }
  return key;
}

void log_notice(NoticeLevel level, const std::string& text) {
  static armap::daemon::RateLimitedLogger limited(std::chrono::seconds(10));
  if (level == NoticeLevel::kWarning || level == NoticeLevel::kError) {
    limited.log(notice_key(text), spdlog_level(level), "{}", text);
  } else {
    spdlog::log(spdlog_level(level), "{}", text);
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// SIGTERM and SIGINT are blocked in every thread and taken by the supervisor with sigtimedwait,
// so no handler runs on a real-time thread and the shutdown order is the supervisor's.
sigset_t block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  return set;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("armapd", "The backpack's acquisition daemon: sensors, online odometry, recording, DDS to the pad.");
  CLI::App& app = cli.app();
  std::string rig_path, record_dir, pose_log, log_level = "info";
  bool no_dds = false;
  app.add_option("--rig", rig_path, "the rig file (default: $ARMAP_RIG, the installed or the source tree's rig.yaml)");
  app.add_option("--record", record_dir, "start a session into this folder at once (it must not exist, or be empty)");
  app.add_option("--pose-log", pose_log, "write every online pose to this TUM file (TST seconds, T_map_base)");
  app.add_option("--log-level", log_level, std::string("log level: ") + std::string(daemon::log_level_words()));
  app.add_flag("--no-dds", no_dds, "no DDS participant (a desk run without the pad)");

  return cli.run(argc, argv, [&] {
    const auto level = daemon::parse_log_level(log_level);
    if (!level) throw tools::UsageError("--log-level: expected one of " + std::string(daemon::log_level_words()));
    daemon::LogOptions log_options;
    log_options.level = *level;
    daemon::init_logging(log_options);
    if (rig_path.empty()) rig_path = config::default_rig_path();
    const config::RigConfig rig = config::load_rig_config(rig_path);
    // Security on and a file wrong: refused here, by name, before any sensor is opened.
    if (!no_dds && !rig.daemon.dds_security.empty()) {
      try {
        daemon::dds::check_security_files(daemon::dds::SecurityFiles::in_folder(rig.daemon.dds_security));
      } catch (const daemon::dds::SecurityError& e) {
        throw std::runtime_error(rig_path + ": daemon.dds_security: " + e.what() +
                                 " (DDS Security is on: armapd does not start without its files; "
                                 "scripts/dds-security/make-certs.sh makes them)");
      }
      spdlog::info("DDS Security on: {}", rig.daemon.dds_security);
    }
    const sigset_t stop_signals = block_stop_signals();
    spdlog::info("{} with rig {} ({})", tools::version_line("armapd"), rig.rig_name, rig_path);

    if (rig.daemon.lock_memory) {
      const daemon::MemoryLockReport lock = daemon::lock_memory();
      if (!lock.ok()) spdlog::warn("{}", lock.describe());
    }
    for (const std::string& line : daemon::recover_interrupted_bundles(rig.daemon.bundle_root)) spdlog::warn("{}", line);

    daemon::DaemonOptions options;
    options.rig_path = rig_path;
    options.rig_text = read_text(rig_path);
    options.record_dir = record_dir;
    options.pose_log = pose_log;
    options.software_version = tools::version_line("armapd");
    options.dds = !no_dds;
    daemon::Daemon d(rig, options);
    d.start(log_notice);

    const daemon::Notifier notifier;
    notifier.ready();
    notifier.status("running");
    spdlog::info("ready: lidars, IMU port, time-server transport and camera open");
    using Clock = std::chrono::steady_clock;
    // Kick at half of WatchdogSec (Notifier's interval already is), and only when every stage made
    // progress since the previous kick.
    const auto kick_every = notifier.watchdog_interval().value_or(std::chrono::microseconds(0));
    auto next_kick = Clock::now();
    for (;;) {
      timespec wait{0, 100'000'000};
      const int sig = sigtimedwait(&stop_signals, nullptr, &wait);
      d.drain_notices(log_notice);
      if (sig == SIGTERM || sig == SIGINT) {
        spdlog::info("{}: stopping", sig == SIGTERM ? "SIGTERM" : "SIGINT");
        break;
      }
      if (kick_every.count() > 0 && Clock::now() >= next_kick) {
        next_kick = Clock::now() + kick_every;
        if (d.all_stages_progressed()) {
          notifier.watchdog();
        } else {
          spdlog::error("watchdog not kicked: no progress in {}", d.stalled_stages());
        }
      }
    }
    notifier.stopping();
    d.stop();
    d.drain_notices(log_notice);
    for (const std::string& line : d.run_summary()) spdlog::info("summary: {}", line);
    spdlog::info("stopped");
    return tools::ExitCode::kOk;
  });
}
