#include "request_command.hpp"

#include <chrono>
#include <cstdio>

#include "armap/daemon/dds/pad_client.hpp"
#include "armap/tools/tool_cli.hpp"

namespace armap::tools::pad {

namespace dds = daemon::dds;

std::string describe_result(const dds::CommandResultData& r, const std::string& rig_name) {
  std::string text = std::string(dds::command_kind_name(r.kind)) + (r.ok ? " ok" : " refused") + " (rig " + rig_name +
                     ", request " + std::to_string(r.request_id) + ")";
  if (!r.reason.empty()) text += ": " + r.reason;
  if (r.ok && r.kind == dds::CommandKind::kCapture) {
    const auto& c = r.capture;
    char pose[160];
    std::snprintf(pose, sizeof pose, "at x %.3f y %.3f z %.3f m, q (%.4f %.4f %.4f %.4f)", c.position[0],
                  c.position[1], c.position[2], c.orientation[0], c.orientation[1], c.orientation[2],
                  c.orientation[3]);
    text += "\ncapture " + std::to_string(c.capture_id) + " at TST " + std::to_string(c.tst_us) + " us " + pose;
    for (const dds::LensResult& lens : c.lenses) {
      text += "\nlens " + std::to_string(lens.lens) + (lens.ok ? " ok" : " FAILED") +
              (lens.reason.empty() ? "" : ": " + lens.reason);
    }
  }
  if (!r.bundle_path.empty()) text += "\nbundle " + r.bundle_path;
  return text;
}

ExitCode run_request(const PadConnection& connection, const RequestOptions& options) {
  dds::PadClient client = connection.client(true);
  dds::CommandRequest request{options.request_id, options.kind, options.argument};
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(options.timeout_s));
  const dds::CommandOutcome outcome = client.request(request, timeout);
  const std::string tool = "armap-pad";
  switch (outcome.status) {
    case dds::CommandOutcome::Status::kAnswered: {
      const dds::CommandResultData& r = *outcome.result;
      std::printf("%s\n", describe_result(r, outcome.rig_name).c_str());
      std::fflush(stdout);
      if (r.ok) return ExitCode::kOk;
      print_error(tool, std::string(dds::command_kind_name(r.kind)) + " refused by rig " + outcome.rig_name + ": " +
                            (r.reason.empty() ? "no reason given" : r.reason));
      return ExitCode::kFailure;
    }
    case dds::CommandOutcome::Status::kNoDaemon:
      print_error(tool, std::string(dds::command_kind_name(options.kind)) + " not sent: " + outcome.detail);
      return ExitCode::kFailure;
    case dds::CommandOutcome::Status::kTimedOut:
      print_error(tool, outcome.detail);
      return ExitCode::kFailure;
  }
  return ExitCode::kFailure;
}

}  // namespace armap::tools::pad
