// armap-replay: a capture bundle played into a running daemon through its real interfaces (HIL).
//   armap-replay BUNDLE [--rig FILE] [--speed X|max] [--json]                  into a running daemon
//   armap-replay BUNDLE --with-daemon --record DIR [--daemon PATH] [--rig FILE]  starts armapd, checks its recording
//   ... --press-captures                          and presses capture over DDS where the bundle's operator did
//   ... --fault KIND@TIME[:ARGS] / --faults FILE  injects field faults (drivers/replay/fault_spec.hpp)
// The library (drivers/replay) does the work; this is the command line, the progress and the output.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "armap/bundle/bundle_reader.hpp"
#include "armap/replay/fault_spec.hpp"
#include "armap/replay/replay_rig.hpp"
#include "armap/replay/replay_run.hpp"
#include "armap/tools/json_output.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/progress.hpp"
#include "armap/tools/tool_cli.hpp"
#include "capture_presser.hpp"
#include "replay_report.hpp"

namespace {

namespace tools = armap::tools;
namespace replay = armap::replay;
namespace fs = std::filesystem;
using tools::ExitCode;

constexpr const char* kTool = "armap-replay";

struct Options {
  replay::ReplayRunOptions run;
  std::string emit_rig;
  double imu_timeout_s = 15, ready_timeout_s = 20, stop_timeout_s = 20, settle_s = 1;
  bool json = false, quiet = false;
  bool press_captures = false;
  double press_timeout_s = 10;
  std::string press_security;
  std::vector<std::string> fault_texts, fault_files;
};

std::chrono::milliseconds to_ms(double s) { return std::chrono::milliseconds(std::llround(s * 1000)); }

void add_speed_option(CLI::App& app, replay::ReplaySpeed& speed) {
  const tools::RealRange range{0.0, replay::kMaxSpeedFactor, true, false,
                               "a factor of the recorded pace; 'max' plays as fast as the replayer can"};
  app.add_option_function<std::string>(
         "--speed",
         [&speed, range](const std::string& text) {
           if (text == "max") {
             speed = replay::ReplaySpeed::as_fast_as_possible();
             return;
           }
           try {
             speed = replay::ReplaySpeed::times(tools::parse_real(text, range));
           } catch (const std::invalid_argument& e) {
             throw CLI::ValidationError("--speed", e.what());
           }
         },
         "playback speed, a factor of the recorded pace, or max [" + tools::describe(range) + " or max]")
      ->default_str("1");
}

void check_record_dir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) {
    throw tools::UsageError("--record " + dir + ": must not exist or be an empty folder (the daemon records into it)");
  }
}

ExitCode emit_rig(const Options& o) {
  const armap::config::RigConfig rig = replay::replay_target_rig(o.run.bundle_dir, o.run.rig_path, o.run.loopback_rig);
  std::ofstream f(o.emit_rig);
  f << armap::config::emit_rig_yaml(rig);
  if (!f.flush()) throw std::runtime_error("cannot write " + o.emit_rig);
  std::printf("wrote %s (the rig the replay plays to: start the daemon with it)\n", o.emit_rig.c_str());
  return ExitCode::kOk;
}

// --fault and --faults: every specification parsed before anything runs, so a typo is a usage
// error naming it (and the file's line), not a replay that silently lacks a fault.
std::vector<replay::Fault> parse_faults(const Options& o) {
  std::vector<replay::Fault> faults;
  try {
    for (const std::string& file : o.fault_files) {
      for (replay::Fault& f : replay::load_fault_file(file)) faults.push_back(std::move(f));
    }
    for (const std::string& text : o.fault_texts) faults.push_back(replay::parse_fault(text));
  } catch (const replay::FaultSpecError& e) {
    throw tools::UsageError(e.what());
  }
  replay::sort_faults(faults);
  return faults;
}

ExitCode run(Options& o) {
  if (!o.emit_rig.empty()) return emit_rig(o);
  o.run.faults = parse_faults(o);
  if (o.run.with_daemon) check_record_dir(o.run.record_dir);
  o.run.imu_configure_timeout = to_ms(o.imu_timeout_s);
  o.run.ready_timeout = to_ms(o.ready_timeout_s);
  o.run.stop_timeout = to_ms(o.stop_timeout_s);
  o.run.settle = to_ms(o.settle_s);
  tools::ProgressReporter progress(kTool, o.quiet);
  o.run.note = [](const std::string& note) { tools::print_error(kTool, note); };
  o.run.progress = [&progress](const replay::ReplayProgress& p) {
    char detail[96];
    std::snprintf(detail, sizeof detail, "%llu datagrams, %llu IMU, %llu CAN, p99 late %.2f ms",
                  static_cast<unsigned long long>(p.lidar_datagrams), static_cast<unsigned long long>(p.imu_messages),
                  static_cast<unsigned long long>(p.can_frames), static_cast<double>(p.late_p99.count()) * 1e-6);
    progress.update(p.fraction, "replay", static_cast<double>(p.lidar_datagrams + p.imu_messages + p.can_frames),
                    "records", detail);
  };
  std::optional<tools::replay_press::CapturePresser> presser;
  if (o.press_captures) {
    if (o.run.speed.max) throw tools::UsageError("--press-captures needs a paced replay (--speed X, not max)");
    armap::bundle::BundleOpenOptions captures_only;
    captures_only.streams = armap::bundle::kCapturesStream;
    captures_only.rig_path = o.run.rig_path;
    std::vector<armap::CaptureEvent> recorded = armap::bundle::BundleReader(o.run.bundle_dir, captures_only).captures();
    // A press's answer comes after the daemon's whole capture (trigger, images); after the last
    // record the replay waits for it a little longer than a press waits.
    const auto press_timeout = to_ms(o.press_timeout_s);
    o.run.make_operator = [&presser, recorded, press_timeout, security = o.press_security](
                              const armap::config::RigConfig& rig) {
      presser.emplace(rig, recorded, press_timeout, security);
      return &*presser;
    };
    o.run.operator_timeout = press_timeout + std::chrono::seconds(2);
  }
  const replay::ReplayRunResult result = replay::run_replay(o.run);
  progress.finish();
  const std::vector<tools::replay_press::Press> presses =
      presser ? presser->presses() : std::vector<tools::replay_press::Press>{};
  const bool presses_ok = tools::replay_press::all_ok(presses);
  if (o.json) {
    nlohmann::json j = tools::replay_report::to_json(result);
    if (o.press_captures) {
      j["presses"] = tools::replay_press::to_json(presses);
      j["ok"] = j["ok"].get<bool>() && presses_ok;
    }
    tools::print_json(j);
  } else {
    tools::replay_report::print_text(result);
    if (o.press_captures) tools::replay_press::print_text(presses);
  }
  if (!result.refusal.empty()) {
    tools::print_error(kTool, "refused: " + result.refusal);
  } else if (result.summary && result.summary->aborted) {
    tools::print_error(kTool, "replay aborted: " + result.summary->abort_reason);
  }
  if (result.daemon && !result.daemon->failure.empty()) tools::print_error(kTool, result.daemon->failure);
  if (result.recording && !result.recording->ok()) {
    tools::print_error(kTool, "not everything sent was recorded: " + result.recording->first_failure());
  }
  if (!presses_ok) tools::print_error(kTool, "not every capture press was taken with all its lenses (see presses)");
  return result.ok() && presses_ok ? ExitCode::kOk : ExitCode::kFailure;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli(kTool,
                     "Plays a capture bundle into a running armapd through its real interfaces (UDP from the "
                     "lidars' addresses, an MTi-3 emulator at the rig's imu.device, the time server's CAN frames and "
                     "its camera answers), on the recording's schedule; with --with-daemon it starts armapd itself and "
                     "checks that its recording holds everything sent.");
  CLI::App& app = cli.app();
  Options o;
  app.add_option("BUNDLE", o.run.bundle_dir, "the capture bundle to play")->required();
  app.add_option("--rig", o.run.rig_path,
                 "the daemon's rig file (default: the bundle manifest's); the bundle's datagrams are matched with the "
                 "manifest's rig");
  add_speed_option(app, o.run.speed);
  app.add_flag("--loopback-rig", o.run.loopback_rig,
               "play onto the loopback (lidar i from 127.0.1.<i+1>, to 127.0.0.1); the daemon must run with that rig "
               "(--emit-rig writes it)");
  CLI::Option* emit =
      app.add_option("--emit-rig", o.emit_rig, "write the rig the replay would play to into FILE and exit");
  tools::add_real_option(app, "--imu-timeout", o.imu_timeout_s,
                         "seconds to wait for the daemon to configure the IMU before playing without it",
                         {0.0, 600.0, false, false, "the daemon's reopen backoff is at most 5 s"})
      ->capture_default_str();
  CLI::Option* with = app.add_flag("--with-daemon", o.run.with_daemon,
                                   "start armapd with a rig derived for this run, replay, stop it, check its recording");
  CLI::Option* record =
      app.add_option("--record", o.run.record_dir, "the folder armapd records into (must not exist or be empty)");
  CLI::Option* daemon = app.add_option("--daemon", o.run.daemon_program,
                                       "the daemon to start (default: armapd beside armap-replay, else on PATH)");
  CLI::Option* daemon_arg =
      app.add_option("--daemon-arg", o.run.daemon_args, "one more argument for the daemon, repeatable; write it --daemon-arg=--opt=value")
          ->allow_extra_args(false);
  CLI::Option* ready = tools::add_real_option(app, "--ready-timeout", o.ready_timeout_s,
                                              "seconds from the daemon's start to its READY=1",
                                              {0.1, 600.0, false, false, "a daemon that needs longer is stuck"});
  CLI::Option* stop = tools::add_real_option(app, "--stop-timeout", o.stop_timeout_s,
                                             "seconds from SIGTERM to the daemon's exit before it is killed",
                                             {0.1, 600.0, false, false, "closing a bundle takes well under this"});
  tools::add_real_option(app, "--settle", o.settle_s,
                         "seconds after the last record, before SIGTERM or the end: the daemon drains its sockets and "
                         "the IMU pty, triggers are still answered",
                         {0.0, 60.0, false, false, "the daemon's buffers hold seconds at most"})
      ->capture_default_str();
  for (CLI::Option* opt : {ready, stop}) opt->capture_default_str()->needs(with);
  for (CLI::Option* opt : {daemon, daemon_arg}) opt->needs(with);
  with->needs(record);
  record->needs(with);
  emit->excludes(with);
  CLI::Option* press =
      app.add_flag("--press-captures", o.press_captures,
                   "play the operator: press capture over DDS (as armap-pad does) at each capture request the bundle "
                   "recorded, so the recording gets the bundle's captures at their instants; fails unless every "
                   "press is taken with all its lenses");
  app.add_option("--press-security", o.press_security,
                 "the pad's DDS Security folder (scripts/dds-security/make-certs.sh's pad/) when the daemon's rig has "
                 "daemon.dds_security")
      ->needs(press);
  tools::add_real_option(app, "--press-timeout", o.press_timeout_s,
                         "seconds a press waits for the daemon's answer (discovery, trigger, the images)",
                         {0.1, 600.0, false, false, "a capture takes well under a second"})
      ->capture_default_str()
      ->needs(press);
  app.add_option("--fault", o.fault_texts,
                 "inject a fault: KIND@TIME[:KEY=VALUE,...], TIME in recorded seconds from the first record; "
                 "repeatable. Kinds (with their defaults):\n" + replay::fault_kinds_help())
      ->allow_extra_args(false);
  app.add_option("--faults", o.fault_files, "a file of fault specifications, one per line, # comments; repeatable")
      ->check(CLI::ExistingFile);
  app.add_option("--fault-seed", o.run.fault_seed, "seed of the faults' random bytes (damaged datagrams, line noise)")
      ->capture_default_str();
  app.add_option("--sent-log", o.run.sent_log_dir,
                 "keep what was actually sent in DIR (sent-lidar.pcap, sent-can.log, sent-imu.xbus); --with-daemon "
                 "otherwise keeps them only for its check");
  app.add_flag("--json", o.json, "print one JSON document on stdout instead of the text");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
  return cli.run(argc, argv, [&] { return run(o); });
}
