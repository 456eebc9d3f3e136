// The command line of an armap tool: CLI11 (`--opt value`, `--opt=value`, -h/--help, --version,
// unknown options and extra arguments refused) and the one policy for what a run prints and
// returns (exit_code.hpp): help and version on stdout, every error on stderr as "TOOL: message".
#pragma once

#include <functional>
#include <string>

#include "armap/tools/cli11.hpp"

#include "armap/tools/exit_code.hpp"

namespace armap::tools {

class ToolCli {
 public:
  // tool: the program name ("armap-sim"); description: the first line of --help.
  ToolCli(std::string tool, const std::string& description);

  CLI::App& app() { return app_; }
  const std::string& tool() const { return tool_; }

  // Parses argv, then runs `body`. Returns the exit status: 0 after --help or --version, 2 for a
  // parse error or a UsageError, 1 for any other exception, else what body returned.
  int run(int argc, char** argv, const std::function<ExitCode()>& body);

 private:
  std::string tool_;
  CLI::App app_;
};

// Prints "TOOL: message" on stderr (the form of every error the tools report).
void print_error(const std::string& tool, const std::string& message);

}  // namespace armap::tools
