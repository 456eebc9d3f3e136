// CLI11 for the tools. g++ 12 at -O2 reports a -Wnull-dereference inside libstdc++'s string move
// as inlined into CLI::detail::split (a false positive: the vector's storage is never null);
// the pragma keeps the warning on for our own code.
#pragma once

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
