// armap-pad: the operator's touch-pad client of armapd over DDS (daemon/dds/README.md). `watch`
// (the default) is the live view; start, stop and capture command the daemon and wait for its
// answer; `state --json` prints one state sample for scripts.
#include <string>

#include "armap/daemon/dds/participant.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/tool_cli.hpp"
#include "pad_connection.hpp"
#include "request_command.hpp"
#include "state_command.hpp"
#include "watch_command.hpp"

namespace {

namespace tools = armap::tools;
namespace pad = armap::tools::pad;
using armap::daemon::dds::CommandKind;

// --timeout-s and the hidden --request-id of start, stop and capture.
CLI::App* add_request_subcommand(CLI::App& app, const std::string& name, const std::string& help,
                                 pad::RequestOptions& o) {
  CLI::App* sub = app.add_subcommand(name, help);
  tools::add_real_option(*sub, "--timeout-s", o.timeout_s, "give up waiting for the daemon's answer after this long",
                         {0.0, 3600.0, true, false, "a wait"});
  // Tests repeat a request id on purpose to see the daemon act once; an operator never needs it.
  tools::add_uint_option(*sub, "--request-id", o.request_id, "request id (default: a fresh random one)",
                         {1, UINT64_MAX, "a request id is a nonzero 64-bit integer"})
      ->group("");
  return sub;
}

}  // namespace

int main(int argc, char** argv) {
  tools::ToolCli cli("armap-pad", "The touch-pad client of armapd over DDS: live view, start/stop/capture, state");
  CLI::App& app = cli.app();
  app.require_subcommand(0, 1);
  pad::PadConnection connection;
  tools::add_uint_option(app, "--domain", connection.domain, "DDS domain id",
                         {0, armap::daemon::dds::kMaxDomainId, "Cyclone's range of domain ids"});
  app.add_option("--interface", connection.interface,
                 "network interface to use, e.g. lo or wlan0 (default: Cyclone's choice)")
      ->check([](const std::string& name) {
        return armap::daemon::dds::valid_interface_name(name) ? std::string() : "not a network interface name: " + name;
      });
  app.add_option("--rig-name", connection.rig_name, "the rig to talk to (default: the one daemon there is)");
  app.add_option("--security", connection.security,
                 "DDS Security: this pad's folder from scripts/dds-security/make-certs.sh (pad/, or viewer/ to only "
                 "watch); needed when the daemon's rig has daemon.dds_security");

  pad::WatchOptions watch;
  CLI::App* watch_cmd = app.add_subcommand("watch", "live view of the daemon (the default): health, guidance, pose, coverage");
  tools::add_real_option(*watch_cmd, "--duration-s", watch.duration_s, "stop after this long (0: at Ctrl-C)",
                         {0.0, 86400.0, false, false, "a duration"});
  watch_cmd->add_flag("--lines", watch.force_lines, "one line per state sample even on a terminal");
  watch_cmd->add_flag("--jsonl", watch.json_lines,
                      "one JSON object per state sample (as `state --json` prints, with received_host_ns), for scripts");

  pad::RequestOptions start, stop, capture;
  start.kind = CommandKind::kStartSession;
  stop.kind = CommandKind::kStopSession;
  capture.kind = CommandKind::kCapture;
  CLI::App* start_cmd = add_request_subcommand(app, "start", "start a recording session", start);
  start_cmd->add_option("--name", start.argument, "session name (default: the daemon's choice)");
  CLI::App* stop_cmd = add_request_subcommand(app, "stop", "stop the recording session", stop);
  CLI::App* capture_cmd = add_request_subcommand(app, "capture", "take a 360 capture (while recording)", capture);

  bool state_json = false;
  double state_timeout_s = 5.0;
  CLI::App* state_cmd = app.add_subcommand("state", "print the daemon's latest state once");
  state_cmd->add_flag("--json", state_json, "as a JSON document");
  tools::add_real_option(*state_cmd, "--timeout-s", state_timeout_s, "fail when no state arrives within this long",
                         {0.0, 3600.0, true, false, "a wait"});

  return cli.run(argc, argv, [&] {
    if (start_cmd->parsed()) return pad::run_request(connection, start);
    if (stop_cmd->parsed()) return pad::run_request(connection, stop);
    if (capture_cmd->parsed()) return pad::run_request(connection, capture);
    if (state_cmd->parsed()) return pad::run_state(connection, state_json, state_timeout_s);
    return pad::run_watch(connection, watch);
  });
}
