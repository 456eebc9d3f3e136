#!/usr/bin/env bash
# Odometry accuracy on simulated walks: every scene x seed with the defaults, then the variants
# (horizontal lidar only, nominal mounts, and on the office: no IMU, no de-skew, the paper's feature
# ablation). Prints one markdown table per group (the tables of docs/odometry.md) and keeps every
# run's output under OUT.
#   scripts/odom-accuracy.sh [--out DIR] [--duration S] [--seeds "1 2 3"]
#                            [--scenes "office campus outdoor corridor_ring corridor_narrow corridor_l"]
#                            [--mount-sigma "M DEG"] [--variants | --no-variants] [--build DIR]
# --mount-sigma: the simulated mounting error's spread per axis (armap-sim --mount-sigma-m/-deg;
# default the simulator's 0.005 m / 0.15 deg). Needs a build (scripts/build.sh). One core per run;
# a 120 s walk takes ~1 min to simulate and ~30 s of odometry on this machine.
set -euo pipefail
cd "$(dirname "$0")/.."

out=out/odom-accuracy
duration=120
seeds="1 2 3"
scenes="office campus outdoor corridor_ring corridor_narrow corridor_l"
variants=1
build=build
sigma=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --scenes) scenes="$2"; shift 2 ;;
    --mount-sigma) sigma="$2"; shift 2 ;;
    --variants) variants=1; shift ;;
    --no-variants) variants=0; shift ;;
    --build) build="$2"; shift 2 ;;
    *) echo "odom-accuracy.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
sim="$build/tools/armap-sim"
odom="$build/tools/armap-odom"
evaluate="$build/tools/armap-eval"
for exe in "$sim" "$odom" "$evaluate"; do
  [[ -x "$exe" ]] || { echo "odom-accuracy.sh: $exe not built (run scripts/build.sh)" >&2; exit 1; }
done
mkdir -p "$out/runs" "$out/bundles"
sim_args=()
tag=""
if [[ -n "$sigma" ]]; then
  read -r sigma_m sigma_deg <<< "$sigma"
  sim_args=(--mount-sigma-m "$sigma_m" --mount-sigma-deg "$sigma_deg")
  tag="-sigma${sigma_m}m${sigma_deg}deg"
fi

bundle_of() {  # scene seed -> bundle dir (simulated once)
  local dir="$out/bundles/$1-seed$2-${duration}s$tag"
  if [[ ! -f "$dir/manifest.json" ]]; then
    rm -rf "$dir"
    "$sim" --scene "$1" --seed "$2" --duration "$duration" --out "$dir" --quiet --no-map "${sim_args[@]}" >&2
  fi
  echo "$dir"
}

# run NAME BUNDLE [armap-odom options...] -> prints a table row
row() {
  local name="$1$tag" bundle="$2"; shift 2
  local dir="$out/runs/$name"
  rm -rf "$dir"
  "$odom" "$bundle" -o "$dir" --quiet --no-scans --no-map "$@" > "$dir.log" 2>&1 || { echo "| $name | odometry failed: see $dir.log |"; return; }
  "$evaluate" "$bundle" "$dir" > "$dir.eval.txt" 2>&1 || { echo "| $name | evaluation failed: see $dir.eval.txt |"; return; }
  "$evaluate" --ref "$bundle/ground_truth/trajectory.tum" --est "$dir/trajectory.tum" --align sim3 \
    --json "$dir/eval-sim3.json" > "$dir.eval-sim3.txt" 2>&1 || { echo "| $name | sim3 evaluation failed |"; return; }
  /usr/bin/python3 - "$dir" "$name" <<'PY'
import json, sys
d, name = sys.argv[1], sys.argv[2]
e = json.load(open(d + "/eval.json"))
s3 = json.load(open(d + "/eval-sim3.json"))
s = json.load(open(d + "/summary.json"))
h = s["health"]
# Scale error of the estimated path: Sim(3) aligns s * est to the reference, so 1/s - 1 is how much
# longer (> 0) or shorter (< 0) the estimate measured the walk.
scale_pct = (1.0 / s3["alignment"]["scale"] - 1.0) * 100.0
print("| %s | %.1f | %.4f | %.4f | %+.3f | %.3f | %.3f | %d/%d/%d | %d | %.1f | %.1f |" % (
    name, e["path_length_m"], e["ate"]["translation_m"]["rmse"], e["ate"]["translation_m"]["max"], scale_pct,
    e["drift"]["translation_pct"]["mean"], e["drift"]["rotation_deg_per_m"]["mean"],
    h["tracking"], h["degraded"], h["lost"], s["flags"]["degenerate"], s["time_ms"]["p50"], s["time_ms"]["p99"]))
PY
}

header() {
  echo
  echo "### $1"
  echo
  echo "| run | path m | ATE rmse m | ATE max m | scale % | drift % (10 m) | drift deg/m | tracking/degraded/lost | degenerate | p50 ms | p99 ms |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|"
}

header "Defaults: both lidars, IMU, features, mount calibration (${duration} s walks)"
for scene in $scenes; do
  for seed in $seeds; do
    row "$scene-seed$seed" "$(bundle_of "$scene" "$seed")"
  done
done

if [[ "$variants" == 1 ]]; then
  header "Horizontal lidar only"
  for scene in $scenes; do
    for seed in $seeds; do
      row "$scene-seed$seed-horizontal-only" "$(bundle_of "$scene" "$seed")" --lidars horizontal
    done
  done
  header "Nominal lidar mounts (no calibration)"
  for scene in $scenes; do
    for seed in $seeds; do
      row "$scene-seed$seed-nominal-mounts" "$(bundle_of "$scene" "$seed")" --no-mount-calibration
    done
  done
  header "Variants on the office walks"
  for seed in $seeds; do
    b="$(bundle_of office "$seed")"
    row "office-seed$seed-no-imu" "$b" --no-imu
    row "office-seed$seed-no-deskew" "$b" --no-deskew
    row "office-seed$seed-c1-only" "$b" --no-curve-angle --no-filters
    row "office-seed$seed-c1-c2" "$b" --no-filters
    row "office-seed$seed-c1-filters" "$b" --no-curve-angle
  done
fi
