#!/usr/bin/env bash
# The test suite under the sanitizers (issue 12, part of the test command and CI): clang builds of
# their own beside the main one.
#   ASan+UBSan  build-asan, everything but the benchmarks: every test of the suite that is not an
#               end-to-end walk (core's parsers, formats, clocks and algorithms, the simulator,
#               drivers, daemon, tools' command lines, systemd unit, interop, the fuzz corpora's
#               regressions, the real captures), then the end-to-end cases at a shorter duration
#               with every tool instrumented: the README's main job on a 15 s office walk
#               (simulate, replay into armapd pressing capture, record, odometry, evaluation, the
#               AR Map and its evaluation) and the fault-injection cases that throw hostile bytes
#               at the daemon (damaged and foreign datagrams, garbage and an unplug on the IMU
#               line, lost time frames, a CAN bus gone, a failed lens);
#   TSan        build-tsan: the daemon's tests (its rings and their stress test, the logger, the
#               watchdog gate, the stages, the recorder on its own thread, the DDS wrapper and
#               bridge against Cyclone's listener threads), then armapd itself, instrumented, in
#               HIL cases with the main build's replay, pad and simulator around it (its six
#               threads, Cyclone's and the signal loop): sessions ended by SIGTERM and SIGKILL, a
#               second daemon refused, an IMU that never answers, a CAN bus gone, the pad starting
#               and stopping sessions, an IMU unplugged, lost lidar datagrams.
# Left out, with why: under ASan the tests that take over 40 s instrumented (listed at
# asan_exclude, with their times: long numeric runs on simulated walks whose code the main job runs
# here too), and the full-length walks (their figures are the main build's). Any finding fails the
# run (-fno-sanitize-recover=all; halt_on_error). Suppressions: one, for TSan inside Cyclone DDS's
# uninstrumented library (tests/tsan.supp says why).
#   scripts/sanitizers.sh [asan|tsan|all]     (default all; tsan needs the main build's tools)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
which=${1:-all}
jobs=${ARMAP_JOBS:-$(nproc)}
main_dir=${ARMAP_BUILD_DIR:-$here/build}
asan_dir=${ARMAP_ASAN_BUILD_DIR:-$here/build-asan}
tsan_dir=${ARMAP_TSAN_BUILD_DIR:-$here/build-tsan}
# Cache keys without this checkout's path, so a clean clone (CI) reuses another checkout's objects.
export CCACHE_BASEDIR=$here CCACHE_NOHASHDIR=1

# ASan+UBSan: the whole suite but the walks, then the walks short (the main job, the fault cases
# with hostile bytes).
# Left out under ASan, each over 40 s instrumented (-O1 runs our numeric code about 10x slower than
# the main build), all of it numeric work on long simulated walks and rooms whose code runs in the
# main job above (odometry, loops, stable map, evaluation): daemon_pipeline_stage_test (over its
# 10 min timeout), test_eval_map_sharpness 151 s, test_loop_verifier 85 s,
# test_odometry_lidar_odometry 85 s, test_stable_map_room 85 s, core_clock_imu_sample_clock_test
# 52 s (12 ten-minute IMU runs), sim_sensors_determinism_test 43 s, sim_camera_feature_match_test
# 41 s, and the real RS-16 capture's odometry (drivers_bundle_input_washing_house_odometry_test; its
# reader runs in drivers_bundle_input_reader_test).
asan_exclude='^(daemon_pipeline_stage_test|test_eval_map_sharpness|test_loop_verifier|test_odometry_lidar_odometry|'\
'test_stable_map_room|core_clock_imu_sample_clock_test|sim_sensors_determinism_test|sim_camera_feature_match_test|'\
'drivers_bundle_input_washing_house_odometry_test)$'
asan_hil='^hil_fault_(lidar_corrupt_random|lidar_foreign|imu_garbage|imu_unplug|pps_loss|can_gone|lens_fail)$'
# TSan: the daemon's tests (DDS's among them), then armapd in HIL cases.
tsan_folders=(tests/daemon)
tsan_exclude='^daemon_pipeline_stage_test$'
tsan_hil='^(hil_daemon_lifecycle|hil_pad_session|hil_fault_imu_unplug|hil_fault_can_gone|hil_fault_lidar_loss)$'

configure() {  # DIR SANITIZER
  # -O1: the sanitizers' own advice; line tables are all a report's stack needs (and quicker to
  # build than -g). No benchmarks. Warnings are the main build's gate (g++ -Werror); clang's
  # extra ones are reported here, not fatal.
  local flags="-O1 -gline-tables-only"
  CC=clang CXX=clang++ cmake -S "$here" -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="$flags" \
    -DCMAKE_C_FLAGS_DEBUG="$flags" -DARMAP_SANITIZER="$2" -DARMAP_BUILD_BENCH=OFF -DARMAP_WERROR=OFF >/dev/null
}

build() {  # DIR FOLDER... -- TARGET...
  local dir=$1 targets=()
  shift
  for t in "$@"; do
    if [[ -d $here/$t ]]; then targets+=("$t/all"); else targets+=("$t"); fi
  done
  cmake --build "$dir" -j "$jobs" --target "${targets[@]}"
}

unit_tests() {  # DIR EXCLUDE FOLDER...
  local dir=$1 exclude=$2
  shift 2
  for t in "$@"; do
    ctest --test-dir "$dir/$t" --output-on-failure -j "$jobs" -LE 'e2e|hil' -E "$exclude"
  done
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
# The one suppression, for Cyclone DDS (not instrumented), is explained in tests/tsan.supp.
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$here/tests/tsan.supp}

if [[ $which == asan || $which == all ]]; then
  echo "== ASan+UBSan: the suite but its walks, then the main job on 15 s and the daemon's hostile-input cases"
  configure "$asan_dir" address,undefined
  cmake --build "$asan_dir" -j "$jobs"
  ctest --test-dir "$asan_dir" --output-on-failure -j "$jobs" -LE 'e2e|hil' -E "$asan_exclude"
  ARMAP_NO_SETUP=1 ARMAP_BUILD_DIR=$asan_dir ARMAP_DURATION=15 ARMAP_OUT=$asan_dir/e2e/office-seed1 \
    "$here/scripts/run-default.sh"
  ctest --test-dir "$asan_dir" --output-on-failure -j "$((2 * jobs))" -R "$asan_hil"  # two per core, as in scripts/test.sh
fi
if [[ $which == tsan || $which == all ]]; then
  echo "== TSan: ${tsan_folders[*]}, then armapd in the HIL cases"
  configure "$tsan_dir" thread
  build "$tsan_dir" "${tsan_folders[@]}" armapd
  unit_tests "$tsan_dir" "$tsan_exclude" "${tsan_folders[@]}"
  # The main build's replay, pad and simulator around the instrumented daemon (hil_common.tool).
  ARMAP_DAEMON=$tsan_dir/tools/armapd ctest --test-dir "$main_dir" --output-on-failure -j "$((2 * jobs))" -R "$tsan_hil"
fi
