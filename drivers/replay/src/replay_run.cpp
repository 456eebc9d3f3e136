#include "armap/replay/replay_run.hpp"

#include <filesystem>
#include <stdexcept>

#include "armap/bundle/bundle_reader.hpp"
#include "armap/replay/local_addresses.hpp"
#include "armap/replay/replay_rig.hpp"
#include "with_daemon.hpp"

namespace armap::replay {

namespace fs = std::filesystem;

const char* to_string(NetworkOutcome outcome) {
  switch (outcome) {
    case NetworkOutcome::kCurrentNamespace:
      return "current-namespace";
    case NetworkOutcome::kOwnNamespace:
      return "own-namespace";
    case NetworkOutcome::kLoopbackRig:
      return "loopback-rig";
  }
  return "?";
}

bool ReplayRunResult::ok() const {
  if (!refusal.empty() || !summary || summary->aborted) return false;
  if (daemon && !daemon->failure.empty()) return false;
  return !recording || recording->ok();
}

config::RigConfig replay_target_rig(const std::string& bundle_dir, const std::string& rig_path, bool loopback) {
  if (!fs::is_directory(bundle_dir)) throw std::runtime_error(bundle_dir + ": no such bundle folder");
  config::RigConfig rig;
  if (!rig_path.empty()) {
    rig = config::load_rig_config(rig_path);
  } else {
    bundle::BundleOpenOptions o;
    o.streams = bundle::kCapturesStream;  // only the manifest's rig is wanted here
    rig = bundle::BundleReader(bundle_dir, o).rig();
  }
  return loopback ? loopback_rig(std::move(rig)) : rig;
}

namespace {

ReplayRunResult into_running_daemon(const ReplayRunOptions& options) {
  ReplayRunResult result;
  const config::RigConfig target = replay_target_rig(options.bundle_dir, options.rig_path, options.loopback_rig);
  if (options.loopback_rig) result.network = NetworkOutcome::kLoopbackRig;
  const NetworkPlan plan = plan_network(target, current_interface_addresses(), false);
  if (plan.choice != NetworkChoice::kCurrent) {
    result.refusal = plan.reason;
    return result;
  }
  ReplaySessionOptions s;
  s.bundle_dir = options.bundle_dir;
  s.rig_path = options.rig_path;
  s.target_rig = target;
  s.speed = options.speed;
  s.imu_configure_timeout = options.imu_configure_timeout;
  s.progress = options.progress;
  s.faults = options.faults;
  s.fault_seed = options.fault_seed;
  s.sent_log_dir = options.sent_log_dir;
  ReplaySession session(s);
  if (options.make_operator) session.set_operator(options.make_operator(target));
  if (!session.wait_for_imu_configuration()) {
    detail::tell(result, options, detail::imu_never_configured(target, options));
  }
  result.summary = session.play();
  // The emulator's pty goes with the session: the daemon reads the last messages first.
  if (!result.summary->aborted) detail::finish_session(session, result, options);
  result.faults = session.fault_timeline();
  return result;
}

}  // namespace

namespace detail {
std::string imu_never_configured(const config::RigConfig& rig, const ReplayRunOptions& options) {
  return "the daemon never configured the IMU (no GoToMeasurement on " + rig.imu.device + " within " +
         std::to_string(options.imu_configure_timeout.count() / 1000) +
         " s): replaying the lidars and CAN without IMU messages";
}

void finish_session(ReplaySession& session, ReplayRunResult& result, const ReplayRunOptions& options) {
  if (!session.serve_while_operator_busy(options.operator_timeout)) {
    tell(result, options,
         "the last capture press had no answer within " + std::to_string(options.operator_timeout.count() / 1000) +
             " s of the last record: stopping anyway");
  }
  session.serve(options.settle);
  session.write_sent_log();
}
}  // namespace detail

ReplayRunResult run_replay(const ReplayRunOptions& options) {
  return options.with_daemon ? detail::replay_with_daemon(options) : into_running_daemon(options);
}

}  // namespace armap::replay
