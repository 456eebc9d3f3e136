#!/usr/bin/env bash
# run_walk.sh SCENE SEED DURATION_S WORK_DIR [global_opt_eval options...]
# Simulates one walk (no ground-truth map: the bench needs the trajectory and the mounts only) and
# evaluates the global optimisation on it twice, the odometry run in process each time: with the
# tilted lidar's mount calibrated while walking (armap-odom's default) and with
# --no-mount-calibration (the rig's nominal mount: the larger start error). The reports go to
# WORK_DIR/SCENE-seedSEED-DURATIONs/{default,nomount}.txt and stdout, the mounts and trajectory
# to out-{default,nomount}/. The bundle is removed afterwards unless KEEP_BUNDLE=1 (0.35 GB per
# 3 minutes); its ground_truth/ is kept.
set -euo pipefail
if [[ $# -lt 4 ]]; then
  echo "usage: run_walk.sh SCENE SEED DURATION_S WORK_DIR [global_opt_eval options...]" >&2
  exit 2
fi
scene=$1 seed=$2 duration=$3 work=$4
shift 4
build=${BUILD:-build}
walk=$work/$scene-seed$seed-${duration}s
mkdir -p "$walk"
if [[ ! -f $walk/bundle/manifest.json ]]; then
  "$build"/tools/armap-sim --scene "$scene" --seed "$seed" --duration "$duration" --no-map --quiet --out "$walk/bundle"
fi
for mode in default nomount; do
  extra=()
  [[ $mode == nomount ]] && extra=(--no-mount-calibration)
  "$build"/bench/global_opt/global_opt_eval "$walk/bundle" "${extra[@]}" --out "$walk/out-$mode" "$@" |
    tee "$walk/$mode.txt"
done
if [[ ${KEEP_BUNDLE:-0} != 1 ]]; then
  rm -f "$walk/bundle/lidar.pcap" "$walk/bundle/imu.xbus" "$walk/bundle/can.log"
fi
