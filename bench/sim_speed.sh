#!/usr/bin/env bash
# Simulation speed on one core: armap-sim on each scene, pinned to CPU 0, with its own timing
# summary (setup, IMU+CAN, lidars with rays/s, ground truth) and the bundle sizes.
#   bench/sim_speed.sh [BUILD_DIR] [DURATION_S]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
duration=${2:-60}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for scene in office campus outdoor; do
  echo "== $scene, ${duration} s, seed 1, one core"
  /usr/bin/time -f "wall %e s, max RSS %M KiB" taskset -c 0 \
    "$build/tools/armap-sim" --scene "$scene" --seed 1 --duration "$duration" --out "$out/$scene" --quiet
  du -sh "$out/$scene" | awk '{print "bundle size " $1}'
done
