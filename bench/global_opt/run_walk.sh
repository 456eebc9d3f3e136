#!/usr/bin/env bash
# run_walk.sh SCENE SEED DURATION_S WORK_DIR [global_opt_eval options...]
# Simulates one walk (no ground-truth map: the bench needs the trajectory and the mounts only),
# runs armap-odom on it twice (default: the tilted lidar's mount calibrated while walking; and
# --no-mount-calibration: the rig's nominal mount, the larger start error), evaluates each with
# global_opt_eval and removes the de-skewed sweeps afterwards (1-2 GB per run). Prints the two
# reports into WORK_DIR/SCENE-seedSEED-DURATIONs/{default,nomount}.txt and on stdout.
set -euo pipefail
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
  "$build"/tools/armap-odom "$walk/bundle" -o "$walk/odom-$mode" --no-map --quiet "${extra[@]}"
  "$build"/bench/global_opt/global_opt_eval "$walk/bundle" "$walk/odom-$mode" --out "$walk/out-$mode" "$@" |
    tee "$walk/$mode.txt"
  rm -rf "$walk/odom-$mode/scans"
done
