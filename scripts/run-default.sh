#!/usr/bin/env bash
# The README's main job on the built-in default: a simulated 60 s scan of the office, written as
# a capture bundle with ground truth and validated against the bundle spec, then the odometry run
# over it and evaluated against the ground truth.
# Later stages (replay through the daemon, global mapping) join this script as they land.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${ARMAP_BUILD_DIR:-$here/build}
out=${ARMAP_OUT:-$here/out/office-seed1}
odom=${out}-odom

"$here/scripts/install-deps.sh"
ARMAP_BUILD_DIR=$build_dir "$here/scripts/build.sh"

# A bundle is never rewritten: this script owns its output folder and starts it afresh.
rm -rf "$out"
"$build_dir/tools/armap-sim" --scene office --seed 1 --duration 60 --out "$out"
"$build_dir/tools/armap-bundle" check "$out"
rm -rf "$odom"
"$build_dir/tools/armap-odom" "$out" -o "$odom"
"$build_dir/tools/armap-eval" "$out" "$odom"
