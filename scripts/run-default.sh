#!/usr/bin/env bash
# The README's main job on the built-in default: a simulated 60 s scan of the office (a capture
# bundle with ground truth, validated against the bundle spec), replayed through armapd by
# armap-replay (UDP from the lidars' addresses, the MTi-3 on a pseudo-terminal, the time server's
# frames; pressing capture where the simulated operator did), which records it; then the offline odometry on that recording, and both trajectories,
# the daemon's online one and the offline one, evaluated against the ground truth side by side;
# last the AR Map of the recording (armap-map: loops, global optimisation with the mounts, the
# stable map, the mesh, a depth map per lens image, armap.json) evaluated against the ground truth
# (armap-eval, which writes the evaluation into report.html), and where report.html is.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${ARMAP_BUILD_DIR:-$here/build}
out=${ARMAP_OUT:-$here/out/office-seed1}
recorded=${out}-recorded
odom=${out}-recorded-odom
map=${out}-recorded-map

"$here/scripts/install-deps.sh"
ARMAP_BUILD_DIR=$build_dir "$here/scripts/build.sh"
tools=$build_dir/tools

# Bundles are never rewritten: this script owns its output folders and starts them afresh.
rm -rf "$out" "$recorded" "$odom" "$map"
"$tools/armap-sim" --scene office --seed 1 --duration 60 --out "$out"
"$tools/armap-bundle" check "$out"

# The daemon and the replay talk over the rig's addresses (192.168.1.x) and DDS: both run in a
# private network namespace so nothing reaches this machine's network. armap-replay makes one
# itself where it may; elsewhere it says why and uses the loopback. It also plays the operator:
# where the simulated operator pressed "capture", it presses it over DDS as the pad does, so the
# recording has the captures (the bundle's lens images, at its instants) that the AR Map needs.
"$tools/armap-replay" "$out" --with-daemon --record "$recorded" --daemon "$tools/armapd" --press-captures
"$tools/armap-bundle" check "$recorded"

"$tools/armap-odom" "$recorded" -o "$odom"
truth=$out/ground_truth/trajectory.tum
echo
echo "== online (armapd, during the replay): $recorded/online_trajectory.tum"
"$tools/armap-eval" --ref "$truth" --est "$recorded/online_trajectory.tum" --json "$recorded/online_eval.json"
echo
echo "== offline (armap-odom on the recording): $odom/trajectory.tum"
"$tools/armap-eval" --ref "$truth" --est "$odom/trajectory.tum" --json "$odom/eval.json"
echo
python3 - "$recorded/online_eval.json" "$odom/eval.json" <<'PY'
import json, sys
online, offline = (json.load(open(p)) for p in sys.argv[1:])
def row(name, d):
    print(f"{name:10s} {d['ate']['translation_m']['rmse'] * 100:8.2f} cm {d['ate']['rotation_deg']['rmse']:9.3f} deg"
          f" {d['drift']['translation_pct']['rmse']:8.3f} %   {d['pairs']:6d}")
print(f"{'':10s} {'ATE t':>11s} {'ATE r':>13s} {'drift':>10s} {'poses':>8s}")
row("online", online)
row("offline", offline)
PY

echo
echo "== the map (armap-map on the recording): $map"
"$tools/armap-map" "$recorded" -o "$map"
echo
"$tools/armap-eval" "$out" "$map" --json "$map/eval.json"
echo
echo "report:          $map/report.html (open it first)"
echo "top view:        $map/topview.png"
echo "map error view:  $map/error_topview.png"
echo "map:             $map/map.ply (and map.pcd), mesh $map/mesh.ply, trajectory $map/trajectory.tum"
echo "AR Map index:    $map/armap.json (images/, depth/, colmap/)"
