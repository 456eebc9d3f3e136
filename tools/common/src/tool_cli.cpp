#include "armap/tools/tool_cli.hpp"

#include <cstdio>
#include <exception>
#include <iostream>
#include <utility>
#include <vector>

#include "armap/tools/build_version.hpp"

namespace armap::tools {

namespace {

constexpr const char* kExitStatusFooter =
    "Exit status: 0 done; 1 failure (bad input data, an I/O error, a check that found violations);\n"
    "2 usage error (unknown option, bad or missing argument, value out of range).";

}  // namespace

ToolCli::ToolCli(std::string tool, const std::string& description) : tool_(std::move(tool)), app_(description, tool_) {
  app_.set_version_flag("--version", version_line(tool_), "Print the version and exit");
  app_.footer(kExitStatusFooter);
  app_.get_formatter()->column_width(34);
}

void print_error(const std::string& tool, const std::string& message) {
  std::fflush(stdout);
  std::fprintf(stderr, "%s: %s\n", tool.c_str(), message.c_str());
}

int ToolCli::run(int argc, char** argv, const std::function<ExitCode()>& body) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version: on stdout
    return app_.exit(e, std::cout, std::cerr);
  } catch (const CLI::ParseError& e) {
    // CLI11 checks required options before it complains about the ones it does not know; the
    // unknown ones are the likelier mistake ("--out" misspelt leaves --out missing), so say them.
    const std::vector<std::string> unknown = app_.remaining(true);
    std::string message = e.what();
    if (!unknown.empty()) {
      message = "unexpected argument" + std::string(unknown.size() > 1 ? "s" : "") + ":";
      for (const std::string& u : unknown) message += " " + u;
    }
    print_error(tool_, message + "\n(see " + tool_ + " --help)");
    return static_cast<int>(ExitCode::kUsage);
  }
  try {
    return static_cast<int>(body());
  } catch (const UsageError& e) {
    print_error(tool_, std::string(e.what()) + "\n(see " + tool_ + " --help)");
    return static_cast<int>(ExitCode::kUsage);
  } catch (const std::exception& e) {
    print_error(tool_, e.what());
    return static_cast<int>(ExitCode::kFailure);
  } catch (...) {
    print_error(tool_, "unexpected exception");
    return static_cast<int>(ExitCode::kFailure);
  }
}

}  // namespace armap::tools
