// dds_intruder: a second participant that tries what DDS Security must stop (issue 12): reading
// the daemon's state, poses and command results and sending it capture commands, with whatever
// security files it is given (none, another CA's, an expired certificate, the viewer's), handed
// to Cyclone as they are: unlike armap-pad it does not check them first, as an attacker would not.
// It prints one JSON line of what it got; the test judges (tests/daemon/dds_security_test.py).
//   dds_intruder --domain D --interface lo [--security DIR] [--rig-name NAME] [--duration-s S]
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "armap/daemon/dds/command_messages.hpp"
#include "armap/daemon/dds/participant.hpp"
#include "armap/daemon/dds/qos.hpp"
#include "armap/daemon/dds/reader.hpp"
#include "armap/daemon/dds/topics.hpp"
#include "armap/daemon/dds/writer.hpp"
#include "armap/tools/number_options.hpp"
#include "armap/tools/tool_cli.hpp"

namespace {

namespace dds = armap::daemon::dds;
using Clock = std::chrono::steady_clock;

struct Options {
  std::uint32_t domain = 0;
  std::string interface, security, rig_name = "backpack-01";
  double duration_s = 8;
};

// An entity that may be refused (its topic too: a permission denied is Cyclone's refusal of the
// topic): the error text when it was.
template <typename T, typename Make>
std::optional<T> attempt(nlohmann::json& report, const char* what, Make make) {
  try {
    std::optional<T> made;
    made.emplace(make());
    report[what] = "created";
    return made;
  } catch (const std::exception& e) {
    report[what] = std::string("refused: ") + e.what();
    return std::nullopt;
  }
}

int run(const Options& o) {
  nlohmann::json report;
  std::optional<dds::Participant> participant;
  try {
    participant.emplace(o.domain, o.interface, dds::security_files_in(o.security));
    report["participant"] = "created";
  } catch (const std::exception& e) {
    report["participant"] = std::string("refused: ") + e.what();
  }
  std::uint64_t states = 0, poses = 0, results = 0, commands_sent = 0;
  std::uint32_t command_readers = 0;
  if (participant) {
    dds::Participant& part = *participant;
    auto state = attempt<dds::Reader<armap_msg_DaemonState>>(report, "state_reader", [&] {
      return dds::Reader<armap_msg_DaemonState>(dds::Topic<armap_msg_DaemonState>(part, dds::kStateTopic), dds::state_qos());
    });
    auto pose = attempt<dds::Reader<armap_msg_PoseSample>>(report, "pose_reader", [&] {
      return dds::Reader<armap_msg_PoseSample>(dds::Topic<armap_msg_PoseSample>(part, dds::kPoseTopic), dds::stream_qos(8));
    });
    auto result = attempt<dds::Reader<armap_msg_CommandResult>>(report, "result_reader", [&] {
      return dds::Reader<armap_msg_CommandResult>(dds::Topic<armap_msg_CommandResult>(part, dds::kCommandResultTopic),
                                                  dds::command_qos());
    });
    auto command = attempt<dds::Writer<armap_msg_Command>>(report, "command_writer", [&] {
      return dds::Writer<armap_msg_Command>(dds::Topic<armap_msg_Command>(part, dds::kCommandTopic), dds::command_qos());
    });
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
    std::uint64_t request = 0x1A7B;
    while (Clock::now() < end) {
      if (command) {
        const auto message = dds::to_message(dds::CommandRequest{++request, dds::CommandKind::kCapture, {}}, o.rig_name);
        try {
          command->write(*message);
          ++commands_sent;
        } catch (const std::exception& e) {
          report["command_write"] = std::string("refused: ") + e.what();
        }
        command_readers = std::max(command_readers, command->matched_readers());
      }
      std::vector<dds::Sample<armap_msg_DaemonState>> s;
      std::vector<dds::Sample<armap_msg_PoseSample>> p;
      std::vector<dds::Sample<armap_msg_CommandResult>> r;
      if (state) states += state->take(s);
      if (pose) poses += pose->take(p);
      if (result) results += result->take(r);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  report["state_samples"] = states;
  report["pose_samples"] = poses;
  report["result_samples"] = results;
  report["commands_sent"] = commands_sent;
  report["command_readers_matched"] = command_readers;
  std::printf("%s\n", report.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  armap::tools::ToolCli cli("dds_intruder", "Tries to read the daemon's topics and send it commands (a test's intruder)");
  CLI::App& app = cli.app();
  Options o;
  armap::tools::add_uint_option(app, "--domain", o.domain, "DDS domain id", {0, dds::kMaxDomainId, "Cyclone's range"});
  app.add_option("--interface", o.interface, "network interface (lo in the tests)");
  app.add_option("--security", o.security, "a folder of security files, used unchecked");
  app.add_option("--rig-name", o.rig_name, "the rig its commands are for");
  armap::tools::add_real_option(app, "--duration-s", o.duration_s, "how long it tries", {0.1, 600.0, false, false, "s"});
  return cli.run(argc, argv, [&] {
    run(o);
    return armap::tools::ExitCode::kOk;
  });
}
