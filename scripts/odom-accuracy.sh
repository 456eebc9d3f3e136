#!/usr/bin/env bash
# Odometry accuracy on simulated walks: every scene x seed, then the variants (horizontal lidar
# only, no IMU, the paper's feature ablation) on the office seeds. Prints one markdown table per
# group (the tables of docs/odometry.md) and keeps every run's output under OUT.
#   scripts/odom-accuracy.sh [--out DIR] [--duration S] [--seeds "1 2 3"] [--scenes "office campus outdoor"]
#                            [--variants | --no-variants] [--build DIR]
# Needs a build (scripts/build.sh). One core per run; a 120 s walk takes ~1 min to simulate and
# ~1 min of odometry on this machine.
set -euo pipefail
cd "$(dirname "$0")/.."

out=out/odom-accuracy
duration=120
seeds="1 2 3"
scenes="office campus outdoor"
variants=1
build=build
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --scenes) scenes="$2"; shift 2 ;;
    --variants) variants=1; shift ;;
    --no-variants) variants=0; shift ;;
    --build) build="$2"; shift 2 ;;
    *) echo "odom-accuracy.sh: unknown argument $1" >&2; exit 1 ;;
  esac
done
sim="$build/tools/armap-sim"
odom="$build/tools/armap-odom"
evaluate="$build/tools/armap-eval"
for exe in "$sim" "$odom" "$evaluate"; do
  [[ -x "$exe" ]] || { echo "odom-accuracy.sh: $exe not built (run scripts/build.sh)" >&2; exit 1; }
done
mkdir -p "$out/runs" "$out/bundles"

bundle_of() {  # scene seed -> bundle dir (simulated once)
  local dir="$out/bundles/$1-seed$2-${duration}s"
  if [[ ! -f "$dir/manifest.json" ]]; then
    rm -rf "$dir"
    "$sim" --scene "$1" --seed "$2" --duration "$duration" --out "$dir" --quiet --no-map >&2
  fi
  echo "$dir"
}

# run NAME BUNDLE [armap-odom options...] -> prints a table row
row() {
  local name="$1" bundle="$2"; shift 2
  local dir="$out/runs/$name"
  rm -rf "$dir"
  "$odom" "$bundle" -o "$dir" --quiet --no-scans "$@" > "$dir.log" 2>&1 || { echo "| $name | odometry failed: see $dir.log |"; return; }
  "$evaluate" "$bundle" "$dir" > "$dir.eval.txt" 2>&1 || { echo "| $name | evaluation failed: see $dir.eval.txt |"; return; }
  /usr/bin/python3 - "$dir" "$name" <<'PY'
import json, sys
d, name = sys.argv[1], sys.argv[2]
e = json.load(open(d + "/eval.json"))
s = json.load(open(d + "/summary.json"))
h = s["health"]
print("| %s | %.1f | %.4f | %.4f | %.3f | %.3f | %d/%d/%d | %.1f | %.1f |" % (
    name, e["path_length_m"], e["ate"]["translation_m"]["rmse"], e["ate"]["translation_m"]["max"],
    e["drift"]["translation_pct"]["mean"], e["drift"]["rotation_deg_per_m"]["mean"],
    h["tracking"], h["degraded"], h["lost"], s["time_ms"]["p50"], s["time_ms"]["p99"]))
PY
}

header() {
  echo
  echo "### $1"
  echo
  echo "| run | path m | ATE rmse m | ATE max m | drift % (10 m) | drift deg/m | tracking/degraded/lost | p50 ms | p99 ms |"
  echo "|---|---|---|---|---|---|---|---|---|"
}

header "Defaults: both lidars, IMU, features, mount refinement (${duration} s walks)"
for scene in $scenes; do
  for seed in $seeds; do
    row "$scene-seed$seed" "$(bundle_of "$scene" "$seed")"
  done
done

if [[ "$variants" == 1 ]]; then
  header "Nominal lidar mounts (no refinement at the first stand)"
  for scene in $scenes; do
    for seed in $seeds; do
      row "$scene-seed$seed-nominal-mounts" "$(bundle_of "$scene" "$seed")" --no-mount-refinement
    done
  done
  header "Variants on the office walks"
  for seed in $seeds; do
    b="$(bundle_of office "$seed")"
    row "office-seed$seed-horizontal-only" "$b" --lidars horizontal
    row "office-seed$seed-no-imu" "$b" --no-imu
    row "office-seed$seed-no-deskew" "$b" --no-deskew
    row "office-seed$seed-c1-only" "$b" --no-curve-angle --no-filters
    row "office-seed$seed-c1-c2" "$b" --no-filters
    row "office-seed$seed-c1-filters" "$b" --no-curve-angle
  done
fi
