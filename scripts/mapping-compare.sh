#!/usr/bin/env bash
# The paper's figure 7 on one bundle: armap-map with each optimisation variant (odometry only,
# pose graph, pose graph + point-to-plane, + the tilted lidar's mount), each evaluated by
# armap-eval against the bundle's ground truth; prints one row per variant.
#   scripts/mapping-compare.sh BUNDLE OUT_DIR [VARIANTS...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
tools=${ARMAP_BUILD_DIR:-$here/build}/tools
bundle=${1:?usage: mapping-compare.sh BUNDLE OUT_DIR [VARIANTS...]}
out=${2:?usage: mapping-compare.sh BUNDLE OUT_DIR [VARIANTS...]}
shift 2
variants=("$@")
[ ${#variants[@]} -gt 0 ] || variants=(odometry pose-graph point-to-plane full)
mkdir -p "$out"
for v in "${variants[@]}"; do
  "$tools/armap-map" "$bundle" -o "$out/$v" --optimisation "$v" --quiet > "$out/$v.log"
  "$tools/armap-eval" "$bundle" "$out/$v" --json "$out/$v/eval.json" > "$out/$v.eval.log" 2>&1
done
python3 - "$out" "${variants[@]}" <<'PY'
import json, sys
out, variants = sys.argv[1], sys.argv[2:]
print(f"{'variant':16s} {'ATE cm':>7s} {'map mean mm':>12s} {'complete %':>11s} {'ghosts %':>9s} {'mount rel mm/deg':>17s} {'loops':>6s} {'wall s':>7s}")
for v in variants:
    e = json.load(open(f"{out}/{v}/eval.json")); s = json.load(open(f"{out}/{v}/summary.json"))
    ate = e["ate"]["translation_m"]["rmse"] * 100
    m = e.get("map", {})
    mean = m.get("error", {}).get("mean_m", float("nan")) * 1000
    comp = m.get("completeness", {}).get("completeness", float("nan")) * 100
    ghosts = e.get("ghosts", {}).get("ghost_share", float("nan")) * 100
    rel = "-"
    for l in e.get("mounts", {}).get("lidars", []):
        if "relative" in l:
            rel = f"{l['relative']['translation_m'] * 1000:.2f} / {l['relative']['rotation_deg']:.3f}"
    print(f"{v:16s} {ate:7.2f} {mean:12.1f} {comp:11.2f} {ghosts:9.3f} {rel:>17s} {s['loops']['accepted']:6d} {s['wall_s']:7.1f}")
PY
