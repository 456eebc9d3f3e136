#!/usr/bin/env bash
# The AR Map's stages timed on one core (issue 11 "Speed"): armap-sim writes a walk with lens
# images, armap-map maps it pinned to CPU 0, and summary.json's stage clock gives the mesh (Poisson
# solve and trim), the depth maps (per lens image and per capture of four) and the export (map.ply,
# map.pcd, trajectory, COLMAP model, armap.json, report.html: the "outputs" stage plus the AR Map's
# index written after the depth maps).
#   bench/mesh/ar_map_stages.sh [BUILD_DIR] [DURATION_S] [IMAGE_SCALE]
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$here/build}
duration=${2:-60}
scale=${3:-0.5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/tools/armap-sim" --scene office --seed 1 --duration "$duration" --image-scale "$scale" --no-map \
  --out "$work/bundle" --quiet
taskset -c 0 "$build/tools/armap-map" "$work/bundle" -o "$work/map" --quiet > /dev/null
/usr/bin/python3 - "$work/map/summary.json" "$duration" "$scale" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
stages = {st["name"]: st for st in s["stages"]}
maps = s["depth_maps"]["written"]
captures = s["images"]["captures"]
print(f"office seed 1, {sys.argv[2]} s, lens images at scale {sys.argv[3]}, one core (taskset -c 0)")
print(f"{'stage':12s} {'wall s':>8s} {'cpu s':>8s} {'peak MB':>8s}")
for name in ("map", "outputs", "mesh", "depth_maps"):
    st = stages[name]
    print(f"{name:12s} {st['wall_s']:8.2f} {st['cpu_s']:8.2f} {st['peak_rss_mb']:8.0f}")
m = s["mesh"]
if m["written"]:
    print(f"mesh: {m['triangles']} triangles, Poisson depth {m['poisson_depth']} ({m['poisson_cell_m']:.3f} m cells): "
          f"solve {m['solve_s']:.2f} s, trim {m['trim_s']:.2f} s, from {s['map']['points']} map points")
if maps:
    d = stages["depth_maps"]["wall_s"]
    print(f"depth maps: {maps} of {captures} captures: {d / maps:.3f} s per lens image, "
          f"{4 * d / maps:.3f} s per capture of four (incl. copying the images)")
PY
