# armap_daemon_runtime: the infrastructure armapd's threads run on (daemon/runtime/README.md):
# lock-free SPSC rings (header-only) with their counters, realtime thread and memory set-up,
# logging on spdlog in the journal's format, and the systemd notify protocol with its watchdog gate.
find_package(Threads REQUIRED)
# Debian's shared libspdlog, built against the external libfmt: spdlog::spdlog brings both.
find_package(spdlog REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

armap_library(armap_daemon_runtime
  SOURCES
    src/cpu_list.cpp
    src/process_rights.cpp
    src/thread_setup.cpp
    src/memory_lock.cpp
    src/logging.cpp
    src/repeat_suppressor.cpp
    src/sd_notify.cpp
    src/watchdog_gate.cpp
    src/latency_histogram.cpp
  DEPS spdlog::spdlog Threads::Threads
  PRIVATE_DEPS PkgConfig::SYSTEMD)
