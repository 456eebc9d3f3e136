#include "with_daemon.hpp"

#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "armap/replay/daemon_process.hpp"
#include "armap/replay/local_addresses.hpp"
#include "armap/replay/network_namespace.hpp"
#include "armap/replay/notify_socket.hpp"
#include "armap/replay/replay_rig.hpp"

namespace armap::replay::detail {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The run's private folder (pty link, rig, notify socket, camera staging), removed afterwards.
class RunDir {
 public:
  RunDir() {
    std::string tmpl = (fs::temp_directory_path() / "armap-replay-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("cannot make a folder like " + tmpl);
    path_ = tmpl;
  }
  ~RunDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  RunDir(const RunDir&) = delete;
  RunDir& operator=(const RunDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Decides where the replay plays (replay_run.hpp) and, for a namespace of our own, enters it.
// Returns the rig with the addresses the replay uses; sets result.network or result.refusal.
config::RigConfig choose_network(config::RigConfig rig, const ReplayRunOptions& options, ReplayRunResult& result) {
  result.network = options.loopback_rig ? NetworkOutcome::kLoopbackRig : NetworkOutcome::kCurrentNamespace;
  const NetworkPlan plan = plan_network(rig, current_interface_addresses(), true);
  if (plan.choice == NetworkChoice::kCurrent) return rig;
  const int e = enter_private_network_namespace();
  if (e == 0) {
    for (const io::Ipv4Address& a : plan.addresses) {
      if (!in_loopback_net(a)) add_interface_address("lo", a);
    }
    result.network = NetworkOutcome::kOwnNamespace;
    tell(result, options,
         plan.reason + ": the daemon and the replay run in a private network namespace with " +
             format_addresses(plan.addresses) + " on its lo");
    return rig;
  }
  config::RigConfig loopback = loopback_rig(std::move(rig));
  std::string moved;
  for (const config::LidarConfig& l : loopback.lidars) moved += (moved.empty() ? "" : ", ") + l.id + " " + l.lidar_ip;
  tell(result, options,
       plan.reason + ", and no network namespace can be made here (unshare(CLONE_NEWNET): " + std::strerror(e) +
           "): replaying onto the loopback instead (" + moved + ", host 127.0.0.1)");
  result.network = NetworkOutcome::kLoopbackRig;
  const NetworkPlan again = plan_network(loopback, current_interface_addresses(), false);
  if (again.choice != NetworkChoice::kCurrent) result.refusal = again.reason;
  return loopback;
}

// Reads notify messages for up to `wait`.
void pump_notify(NotifySocket& notify, std::chrono::milliseconds wait) {
  pollfd p{notify.fd(), POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(wait.count())) > 0) notify.receive();
}

void wait_ready(DaemonProcess& daemon, NotifySocket& notify, const ReplayRunOptions& options, DaemonOutcome& out) {
  const auto start = Clock::now();
  while (Clock::now() - start < options.ready_timeout) {
    pump_notify(notify, std::chrono::milliseconds(20));
    if (notify.seen("READY=1")) {
      out.ready = true;
      out.ready_after_s = std::chrono::duration<double>(Clock::now() - start).count();
      return;
    }
    if (const auto status = daemon.poll_exit()) {
      out.wait_status = status;
      out.exit_description = describe_wait_status(*status);
      out.failure = out.program + " " + out.exit_description + " before it said READY=1" +
                    (notify.last_status().empty() ? "" : " (its last STATUS: " + notify.last_status() + ")");
      return;
    }
  }
  out.failure = out.program + " did not say READY=1 within " + std::to_string(options.ready_timeout.count() / 1000) +
                " s";
}

void stop(DaemonProcess& daemon, NotifySocket& notify, const ReplayRunOptions& options, DaemonOutcome& out) {
  if (!out.wait_status) {
    daemon.signal(SIGTERM);
    const auto start = Clock::now();
    while (!daemon.poll_exit() && Clock::now() - start < options.stop_timeout) {
      pump_notify(notify, std::chrono::milliseconds(10));
    }
    if (!daemon.poll_exit()) {
      daemon.signal(SIGKILL);
      daemon.wait_exit(std::chrono::seconds(5));
      if (out.failure.empty()) {
        out.failure = out.program + " did not exit within " + std::to_string(options.stop_timeout.count() / 1000) +
                      " s of SIGTERM (killed)";
      }
    }
    out.wait_status = daemon.poll_exit();
  }
  notify.receive();
  out.stopping_seen = notify.seen("STOPPING=1");
  if (out.wait_status) {
    out.exit_description = describe_wait_status(*out.wait_status);
    if (out.failure.empty() && !exited_cleanly(*out.wait_status)) out.failure = out.program + " " + out.exit_description;
  }
}

}  // namespace

ReplayRunResult replay_with_daemon(const ReplayRunOptions& options) {
  ReplayRunResult result;
  DaemonOutcome& out = result.daemon.emplace();
  out.program = options.daemon_program.empty() ? find_daemon_program("armapd") : options.daemon_program;
  if (out.program.empty()) {
    result.refusal = "no armapd beside this program nor on PATH: name the daemon with --daemon PATH";
    return result;
  }
  // Before any thread exists: unshare() moves only the calling thread (network_namespace.hpp).
  config::RigConfig rig = replay_target_rig(options.bundle_dir, options.rig_path, options.loopback_rig);
  rig = choose_network(std::move(rig), options, result);
  if (!result.refusal.empty()) return result;

  const RunDir run;
  const DaemonRigPaths paths = daemon_rig_paths(run.path().string(), options.record_dir, ::getpid());
  const config::RigConfig daemon_rig_config = daemon_rig(rig, paths);
  fs::create_directories(paths.camera_directory);
  // The daemon copies the rig it runs with into its bundle's manifest: that is where it stays.
  const std::string rig_file = (run.path() / "rig.yaml").string();
  {
    std::ofstream f(rig_file);
    f << config::emit_rig_yaml(daemon_rig_config);
    if (!f) throw std::runtime_error("cannot write " + rig_file);
  }

  ReplaySessionOptions s;
  s.bundle_dir = options.bundle_dir;
  s.rig_path = options.rig_path;
  s.target_rig = daemon_rig_config;
  s.speed = options.speed;
  s.imu_configure_timeout = options.imu_configure_timeout;
  s.progress = options.progress;
  s.faults = options.faults;
  s.fault_seed = options.fault_seed;
  s.sent_log_dir = options.sent_log_dir.empty() ? (run.path() / "sent").string() : options.sent_log_dir;
  DaemonProcess* running = nullptr;
  s.keep_going = [&running] { return running == nullptr || !running->poll_exit(); };
  ReplaySession session(s);  // the pty link and the CAN end exist before the daemon looks for them

  NotifySocket notify((run.path() / "notify").string());
  out.command = {"--rig", rig_file, "--record", options.record_dir, "--pose-log",
                 (fs::path(options.record_dir) / "online_trajectory.tum").string()};
  out.command.insert(out.command.end(), options.daemon_args.begin(), options.daemon_args.end());
  DaemonProcess daemon({out.program, out.command, notify.address()});
  out.command.insert(out.command.begin(), out.program);
  out.pid = daemon.pid();
  running = &daemon;

  wait_ready(daemon, notify, options, out);
  if (out.ready) {
    if (!session.wait_for_imu_configuration() && !daemon.poll_exit()) {
      tell(result, options, imu_never_configured(daemon_rig_config, options));
    }
    // In this namespace, with the daemon's DDS up (READY=1 comes after its participant).
    if (options.make_operator) session.set_operator(options.make_operator(daemon_rig_config));
    result.summary = session.play();
    if (!result.summary->aborted) finish_session(session, result, options);
    result.faults = session.fault_timeline();
  }
  const bool died_early = out.ready && daemon.poll_exit().has_value();
  stop(daemon, notify, options, out);
  if (died_early) out.failure = out.program + " " + out.exit_description + " during the replay, before SIGTERM";
  if (out.ready) {
    RecordingCheckInput in;
    in.bundle_dir = options.bundle_dir;
    in.bundle_options = session.bundle_open_options();
    in.routes = &session.routes();
    in.target_rig = &daemon_rig_config;
    in.sent = &session.sent();
    in.imu = &session.imu_stream();
    in.record_dir = options.record_dir;
    result.recording = check_recording(in);
  }
  return result;
}

}  // namespace armap::replay::detail
