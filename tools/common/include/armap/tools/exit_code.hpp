// The exit statuses of every armap tool, decided in one place (ToolCli::run):
//   0  done;
//   1  failure: unreadable or bad input data, an I/O error, a check that found violations;
//   2  usage: an unknown option, a missing or malformed argument, a value out of its range.
#pragma once

#include <stdexcept>

namespace armap::tools {

enum class ExitCode : int { kOk = 0, kFailure = 1, kUsage = 2 };

// An argument error found after parsing (options that exclude each other, a value only the input
// can refute): ToolCli::run prints it and exits 2, like CLI11's own parse errors.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace armap::tools
