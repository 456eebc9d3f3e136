#!/usr/bin/env bash
# The tests of the code that takes hostile bytes and runs threads, under the sanitizers (issue 12,
# part of the test command and CI): clang builds of their own, beside the main one.
#   ASan+UBSan  build-asan: the pure parsers and formats (core types, io, config, bundle, clock),
#               every driver (net, RS-16, Xbus + MTi-3 session, time server, camera, bundle input,
#               the replay) and the daemon's stages, rings and DDS wrapper, with their tests;
#   TSan        build-tsan: the daemon's threads' building blocks (the SPSC rings and their stress
#               test, the monitored rings, the rate-limited logger, the log sink, the watchdog
#               gate) and the DDS wrapper and bridge (Cyclone's listener threads against ours).
# The algorithm libraries (registration, odometry, mapping) and the long end-to-end cases run in
# the main build only: instrumented they would take the whole CI budget on two cores, and they
# neither parse bytes from the wire nor share memory between threads. The daemon's stages run
# under ASan+UBSan (their tests drive them from one thread); under TSan they would pull every
# algorithm library into a third build. Any finding fails the run
# (-fno-sanitize-recover=all; halt_on_error). Suppressions: one, for TSan inside Cyclone DDS's
# uninstrumented library (tests/tsan.supp says why).
#   scripts/sanitizers.sh [asan|tsan|all]     (default all)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
which=${1:-all}
jobs=${ARMAP_JOBS:-$(nproc)}
asan_dir=${ARMAP_ASAN_BUILD_DIR:-$here/build-asan}
tsan_dir=${ARMAP_TSAN_BUILD_DIR:-$here/build-tsan}

# Test folders (every test in them), and single tests by name (tests/core's own, the core types).
asan_tests=(tests/core/io tests/core/config tests/core/bundle tests/core/clock tests/drivers tests/daemon)
asan_single=(test_core_time test_core_pose test_core_scan test_core_kannala_brandt)
# daemon_pipeline_stage_test drives 20 s of office walk through the whole odometry: 49 s in the main
# build, over 10 min instrumented (its timeout); its datagram path is the router and Rs16Stream,
# which drivers/robosense and drivers/bundle_input test here.
asan_exclude='^daemon_pipeline_stage_test$'
tsan_tests=()
tsan_single=(daemon_spsc_ring_test daemon_spsc_ring_stress_test daemon_monitored_ring_test daemon_thread_setup_test
             daemon_rate_limited_logger_test daemon_watchdog_gate_test daemon_logging_test test_dds_fields
             test_dds_command_ledger test_dds_security_monitor test_dds_wrapper test_dds_bridge)

configure() {  # DIR SANITIZER
  # -O1: the sanitizers' own advice (fast enough to run, quick to build); no benchmarks. Warnings
  # are the main build's gate (g++ -Werror); clang's extra ones are reported here, not fatal.
  CC=clang CXX=clang++ cmake -S "$here" -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
    -DCMAKE_C_FLAGS_DEBUG="-O1 -g" -DARMAP_SANITIZER="$2" -DARMAP_BUILD_BENCH=OFF -DARMAP_WERROR=OFF >/dev/null
}

build_and_test() {  # DIR "FOLDER..." "TEST..." [EXCLUDE_REGEX]
  local dir=$1
  local -a folders=($2) singles=($3)
  local exclude=${4:-^$}
  local targets=()
  for t in "${folders[@]+"${folders[@]}"}"; do targets+=("$t/all"); done
  targets+=("${singles[@]}")
  cmake --build "$dir" -j "$jobs" --target "${targets[@]}"
  for t in "${folders[@]+"${folders[@]}"}"; do
    ctest --test-dir "$dir/$t" --output-on-failure -j "$jobs" -LE 'e2e|hil' -E "$exclude"
  done
  if ((${#singles[@]} > 0)); then
    local names
    names=$(IFS='|'; echo "${singles[*]}")
    ctest --test-dir "$dir" --output-on-failure -j "$jobs" -R "^($names)\$"
  fi
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
# The one suppression, for Cyclone DDS (not instrumented), is explained in tests/tsan.supp.
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$here/tests/tsan.supp}

if [[ $which == asan || $which == all ]]; then
  echo "== ASan+UBSan: ${asan_tests[*]}"
  configure "$asan_dir" address,undefined
  build_and_test "$asan_dir" "${asan_tests[*]}" "${asan_single[*]}" "$asan_exclude"
fi
if [[ $which == tsan || $which == all ]]; then
  echo "== TSan: ${tsan_tests[*]}"
  configure "$tsan_dir" thread
  build_and_test "$tsan_dir" "${tsan_tests[*]:-}" "${tsan_single[*]}"
fi
