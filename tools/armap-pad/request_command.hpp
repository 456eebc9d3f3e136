// `armap-pad start|stop|capture`: one Command with a fresh request id (or --request-id), the
// wait for its CommandResult, the result on stdout; exit 0 when the daemon did it, 1 when it
// refused, was not there or did not answer in time, with the reason on stderr.
#pragma once

#include <cstdint>
#include <string>

#include "armap/daemon/dds/command.hpp"
#include "armap/tools/exit_code.hpp"
#include "pad_connection.hpp"

namespace armap::tools::pad {

struct RequestOptions {
  daemon::dds::CommandKind kind = daemon::dds::CommandKind::kStartSession;
  std::string argument;         // start --name
  double timeout_s = 10.0;
  std::uint64_t request_id = 0;  // 0: a fresh random one (tests repeat one on purpose)
};

ExitCode run_request(const PadConnection& connection, const RequestOptions& options);

// The result as printed: "capture ok: capture 3 at TST 1234 us, ...".
std::string describe_result(const daemon::dds::CommandResultData& result, const std::string& rig_name);

}  // namespace armap::tools::pad
