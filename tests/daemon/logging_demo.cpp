// daemon_logging_demo [--log-level LEVEL]: logs one line at each level and five repeats of one
// rate-limited key through armap_daemon_runtime's logging, so logging_test can look at what
// reaches stderr when run by systemd, on a terminal or into a pipe.
#include <chrono>
#include <cstdio>
#include <string>

#include "armap/daemon/logging.hpp"
#include "armap/daemon/rate_limited_logger.hpp"

int main(int argc, char** argv) {
  armap::daemon::LogOptions options;
  options.program = "logging_demo";
  if (argc > 1) {
    const auto level = argc == 3 && std::string(argv[1]) == "--log-level" ? armap::daemon::parse_log_level(argv[2])
                                                                           : std::nullopt;
    if (!level) {
      std::fprintf(stderr, "logging_demo: usage: logging_demo [--log-level %s]\n",
                   std::string(armap::daemon::log_level_words()).c_str());
      return 2;
    }
    options.level = *level;
  }
  armap::daemon::init_logging(options);
  spdlog::debug("demo debug");
  spdlog::info("demo info");
  spdlog::warn("demo warning");
  spdlog::error("demo error");
  armap::daemon::RateLimitedLogger limited(std::chrono::hours(1));
  for (int i = 0; i < 5; ++i) limited.warn("demo.repeat", "demo repeat {}", i);
  return 0;
}
