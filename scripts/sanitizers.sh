#!/usr/bin/env bash
# The test suite under the sanitizers (issue 12, part of the test command and CI): clang builds of
# their own beside the main one.
#   ASan+UBSan  build-asan, everything but the benchmarks: every test of the suite that is not an
#               end-to-end walk (core's parsers, formats, clocks and algorithms, the simulator,
#               drivers, daemon, tools' command lines, systemd unit, interop, the fuzz corpora's
#               regressions, the real captures), then the end-to-end path at a shorter duration
#               with every tool instrumented: a 12 s office walk simulated, replayed into armapd
#               pressing capture with hostile bytes on each of its links, recorded and checked,
#               then the odometry, the AR Map and their evaluations (asan_walk below);
#   TSan        build-tsan: the daemon's tests (its rings and their stress test, the logger, the
#               watchdog gate, the stages, the recorder on its own thread, the DDS wrapper and
#               bridge against Cyclone's listener threads), then armapd itself, instrumented, in
#               HIL cases with the main build's replay, pad and simulator around it (its six
#               threads, Cyclone's and the signal loop): sessions ended by SIGTERM and SIGKILL, a
#               second daemon refused, an IMU that never answers, a CAN bus gone, the pad starting
#               and stopping sessions, a disk filling up, an IMU unplugged and replugged.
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

# ASan+UBSan: the whole suite but the walks, then one walk, short, with hostile bytes (asan_walk).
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
# TSan: the daemon's tests (DDS's among them), then armapd in HIL cases: those whose checks do not
# time the pipeline (instrumented it runs 5-15x slower, falls behind real time and drops; a sweep can
# take over 5 s, so the watchdog and the 1 s flag deadlines are the main build's to check).
# (daemon_pipeline_stage_test is not built under TSan: tests/daemon/CMakeLists.txt says why.)
tsan_hil='^(hil_daemon_lifecycle|hil_pad_session|hil_full_disk|hil_fault_imu_unplug|hil_fault_can_gone)$'

configure() {  # DIR SANITIZER
  # -O1: the sanitizers' own advice; line tables are all a report's stack needs (and quicker to
  # build than -g). No benchmarks. Warnings are the main build's gate (g++ -Werror); clang's
  # extra ones are reported here, not fatal.
  local flags="-O1 -gline-tables-only"
  CC=clang CXX=clang++ cmake -S "$here" -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="$flags" \
    -DCMAKE_C_FLAGS_DEBUG="$flags" -DARMAP_SANITIZER="$2" -DARMAP_BUILD_BENCH=OFF -DARMAP_WERROR=OFF >/dev/null
}

# The walks, short, through every tool instrumented: a 12 s office walk simulated, replayed into
# armapd (pressing capture) with hostile bytes on each of its links (damaged, foreign, duplicated and
# reordered datagrams, line noise and bad checksums on the IMU, lost time frames), every byte that
# reached the daemon checked in its recording (the replay's check), then the odometry, the AR Map
# and both evaluations. Instrumented, the daemon falls behind real time and drops in its pipeline
# (counted): the HIL cases' deadlines are the main build's to check.
asan_walk() {
  local t=$asan_dir/tools e2e=$asan_dir/e2e
  rm -rf "$e2e"
  mkdir -p "$e2e"
  "$t/armap-sim" --scene office --seed 1 --duration 12 --no-map --quiet --out "$e2e/office"
  "$t/armap-bundle" check "$e2e/office" >/dev/null
  "$t/armap-replay" "$e2e/office" --with-daemon --record "$e2e/rec" --daemon "$t/armapd" --press-captures --quiet \
    --fault lidar_corrupt@2:how=random --fault lidar_foreign@3 --fault lidar_duplicate@4 --fault lidar_reorder@5 \
    --fault imu_garbage@6 --fault imu_bad_checksum@6.5:count=3 --fault pps_loss@7 --fault pulse_loss@8 \
    --fault lidar_corrupt@9:how=tail
  "$t/armap-odom" "$e2e/rec" -o "$e2e/odom" --quiet
  "$t/armap-eval" "$e2e/office" "$e2e/odom" --quiet
  "$t/armap-map" "$e2e/rec" -o "$e2e/map" --quiet
  "$t/armap-eval" "$e2e/office" "$e2e/map" --quiet
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
# The one suppression, for Cyclone DDS (not instrumented), is explained in tests/tsan.supp.
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$here/tests/tsan.supp}

if [[ $which == asan || $which == all ]]; then
  echo "== ASan+UBSan: the suite but its walks, then a 12 s walk with hostile bytes through every tool"
  configure "$asan_dir" address,undefined
  cmake --build "$asan_dir" -j "$jobs"
  ctest --test-dir "$asan_dir" --output-on-failure -j "$jobs" -LE 'e2e|hil' -E "$asan_exclude"
  asan_walk
fi
if [[ $which == tsan || $which == all ]]; then
  echo "== TSan: tests/daemon, then armapd in the HIL cases"
  configure "$tsan_dir" thread
  cmake --build "$tsan_dir" -j "$jobs" --target tests/daemon/all armapd
  ctest --test-dir "$tsan_dir/tests/daemon" --output-on-failure -j "$jobs" -LE 'e2e|hil'
  # The main build's replay, pad and simulator around the instrumented daemon (hil_common.tool).
  ARMAP_DAEMON=$tsan_dir/tools/armapd ctest --test-dir "$main_dir" --output-on-failure -j "$((2 * jobs))" -R "$tsan_hil"
fi
