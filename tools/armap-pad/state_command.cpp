#include "state_command.hpp"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "armap/daemon/dds/pad_client.hpp"
#include "armap/tools/json_output.hpp"
#include "state_json.hpp"
#include "watch_view.hpp"

namespace armap::tools::pad {

ExitCode run_state(const PadConnection& connection, bool json, double timeout_s) {
  daemon::dds::PadClient client = connection.client(false);
  const auto state = client.wait_for_state(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(timeout_s)));
  if (!state) {
    const std::string rig = connection.rig_name.empty() ? "any rig" : "rig " + connection.rig_name;
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%g", timeout_s);
    throw std::runtime_error("no state from " + rig + " on DDS domain " + std::to_string(connection.domain) +
                             " within " + seconds + " s (" + std::to_string(client.daemons()) + " daemon(s) seen)");
  }
  if (json) {
    nlohmann::json doc = json_document("armap-pad");
    doc["state"] = state_json(**state);
    print_json(doc);
  } else {
    std::printf("%s\n", state_line(**state).c_str());
  }
  return ExitCode::kOk;
}

}  // namespace armap::tools::pad
