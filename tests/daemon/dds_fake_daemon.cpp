// dds_fake_daemon: armapd's DDS face without the sensors, for the tests of armap-pad and of the
// Fast DDS interop. It publishes DaemonState, PoseSample and MapPreview at --rate-hz through the
// real DdsBridge and answers commands (fake_rig.hpp: START and STOP ok, CAPTURE refused "not
// recording" unless a session was started). Every action and refusal is a line on stdout
// ("acted capture request 7"), so a test can count what it did; repeats of a request never reach
// it (the bridge's ledger answers them).
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "armap/daemon/dds/dds_bridge.hpp"
#include "armap/daemon/dds/message_names.hpp"
#include "armap/daemon/dds/participant.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/tool_cli.hpp"
#include "fake_rig.hpp"

namespace {

namespace dds = armap::daemon::dds;
namespace tools = armap::tools;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};

void on_signal(int) { g_stop = true; }

struct Options {
  std::uint32_t domain = 0;
  std::string interface;
  std::string rig_name = "backpack-01";
  double rate_hz = 5.0;
  double duration_s = 0.0;
  std::vector<std::string> flags;
};

std::int64_t host_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

tools::ExitCode run(const Options& o) {
  std::vector<armap_msg_GuidanceFlag> flags;
  for (const std::string& name : o.flags) {
    const auto flag = dds::guidance_flag_from_name(name);
    if (!flag) throw tools::UsageError("--flag " + name + ": not a guidance flag (e.g. DISK_LOW, LIDAR_SILENT)");
    flags.push_back(*flag);
  }
  dds::DdsBridge bridge(o.domain, o.interface, o.rig_name);
  armap::test::FakeRig rig(flags, host_now_ns());
  std::printf("ready rig %s domain %u\n", o.rig_name.c_str(), o.domain);
  std::fflush(stdout);

  const Clock::time_point start = Clock::now();
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.rate_hz));
  Clock::time_point next_tick = start;
  std::uint64_t tick = 0;
  std::uint64_t state_seq = 0;
  const auto publish_state = [&](double t_s) {
    auto state = bridge.new_state();
    rig.fill_state(*state, ++state_seq, host_now_ns(), t_s);
    bridge.publish_state(*state);
  };
  std::vector<dds::CommandRequest> requests;
  while (!g_stop) {
    const Clock::time_point now = Clock::now();
    const double t_s = std::chrono::duration<double>(now - start).count();
    if (o.duration_s > 0 && t_s >= o.duration_s) break;
    if (now >= next_tick) {
      ++tick;
      publish_state(t_s);
      auto pose = bridge.new_pose();
      rig.fill_pose(*pose, tick, t_s);
      bridge.publish_pose(*pose);
      auto preview = bridge.new_preview();
      rig.fill_preview(*preview, tick, t_s);
      bridge.publish_preview(*preview);
      next_tick += period;
    }
    // Commands are answered as they come, not at the next tick (the RTT test measures this path).
    bridge.wait_for_commands(std::max(Clock::duration::zero(), next_tick - Clock::now()));
    requests.clear();
    bridge.take_commands(requests);
    for (const dds::CommandRequest& request : requests) {
      std::string log;
      const double answered_s = std::chrono::duration<double>(Clock::now() - start).count();
      const dds::CommandResultData result = rig.handle(request, answered_s, log);
      // A state change is published at once, before the answer: a pad that asks for the state
      // after its answer must see the session it started, not wait for the next period.
      publish_state(answered_s);
      bridge.publish_result(result);
      std::fputs(log.c_str(), stdout);
      std::fflush(stdout);
    }
  }
  return tools::ExitCode::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("dds_fake_daemon", "armapd's DDS side without sensors: state, poses, previews; answers commands");
  CLI::App& app = cli.app();
  Options o;
  tools::add_uint_option(app, "--domain", o.domain, "DDS domain id", {0, dds::kMaxDomainId, "Cyclone's range"});
  app.add_option("--interface", o.interface, "network interface to pin DDS to (empty: Cyclone's choice)");
  app.add_option("--rig-name", o.rig_name, "the rig name it publishes as")->capture_default_str();
  tools::add_real_option(app, "--rate-hz", o.rate_hz, "samples per second of each topic",
                         {0.0, 1000.0, true, false, "a rate"});
  tools::add_real_option(app, "--duration-s", o.duration_s, "stop after this long (0: at SIGTERM/SIGINT)",
                         {0.0, 86400.0, false, false, "a duration"});
  app.add_option("--flag", o.flags, "a guidance flag that holds throughout (repeatable), e.g. DISK_LOW");
  ::signal(SIGTERM, on_signal);
  ::signal(SIGINT, on_signal);
  return cli.run(argc, argv, [&] { return run(o); });
}
