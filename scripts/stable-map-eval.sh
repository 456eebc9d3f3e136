#!/usr/bin/env bash
# Map fusion policies on simulated walks with people (core/stable_map/README.md): for every scene x
# seed, simulate, run the odometry, then build/bench/stable_map/stable_map_eval with the odometry's
# poses and with the ground-truth poses; one JSON per run under OUT, and a markdown table of the
# figures summed over all runs (SA, DA over all stitched points; ghost and coverage over all maps).
#   scripts/stable-map-eval.sh [--out DIR] [--duration S] [--seeds "1 2"] [--scenes "office campus"]
#                              [--poses "odometry truth"] [--only VARIANT,...] [--build DIR]
# Variant names: see parse_variant in bench/stable_map/stable_map_eval.cpp.
set -euo pipefail
cd "$(dirname "$0")/.."

out=out/stable-map
duration=60
seeds="1 2"
scenes="office campus corridor_ring outdoor"
only=""
poses_list="odometry truth"
build=build
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --scenes) scenes="$2"; shift 2 ;;
    --only) only="--only $2"; shift 2 ;;
    --poses) poses_list="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    *) echo "stable-map-eval.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
sim="$build/tools/armap-sim"
odom="$build/tools/armap-odom"
evaluate="$build/bench/stable_map/stable_map_eval"
for exe in "$sim" "$odom" "$evaluate"; do
  [[ -x "$exe" ]] || { echo "stable-map-eval.sh: $exe not built" >&2; exit 1; }
done
mkdir -p "$out"
for scene in $scenes; do
  for seed in $seeds; do
    run="$out/$scene-seed$seed"
    if [[ ! -f "$run/bundle/manifest.json" ]]; then
      rm -rf "$run/bundle"
      "$sim" --scene "$scene" --seed "$seed" --duration "$duration" --out "$run/bundle" --quiet >/dev/null
    fi
    if [[ ! -f "$run/odom/trajectory.tum" ]]; then
      "$odom" "$run/bundle" -o "$run/odom" --no-map --quiet >/dev/null
    fi
    for poses in $poses_list; do
      echo "== $scene seed $seed, $poses poses" >&2
      # shellcheck disable=SC2086
      "$evaluate" "$run/bundle" "$run/odom" --poses "$poses" $only --json "$run/$poses.json" >&2
    done
  done
done
python3 - "$out" <<'PY'
import json, math, pathlib, sys
runs = sorted(pathlib.Path(sys.argv[1]).glob("*/*.json"))
for poses in ("odometry", "truth"):
    agg = {}
    order = []
    for f in runs:
        j = json.loads(f.read_text())
        if j["poses"] != poses: continue
        for v in j["variants"]:
            a = agg.setdefault(v["name"], {"runs": 0, "min_sa": 1, "max_ghost": 0, "min_cov": 1, "min_cov2": 1, "min_covn": 1, "k": {}})
            if v["name"] not in order: order.append(v["name"])
            a["runs"] += 1
            a["min_sa"] = min(a["min_sa"], v["sa"]); a["max_ghost"] = max(a["max_ghost"], v["ghost_share"])
            a["min_cov"] = min(a["min_cov"], v["coverage"])
            a["min_cov2"] = min(a["min_cov2"], v["coverage_seen_twice"]); a["min_covn"] = min(a["min_covn"], v["coverage_near"])
            for k in ("stitched_static", "stitched_dynamic", "kept_static", "kept_dynamic", "points", "output_ghost"):
                a["k"][k] = a["k"].get(k, 0) + v[k]
            a["k"]["cov_sum"] = a["k"].get("cov_sum", 0) + v["coverage"]
            a["k"]["cov2_sum"] = a["k"].get("cov2_sum", 0) + v["coverage_seen_twice"]
            a["k"]["covn_sum"] = a["k"].get("covn_sum", 0) + v["coverage_near"]
            a["k"]["ms"] = a["k"].get("ms", 0) + v["ms_per_scan"]
    if not agg: continue
    nruns = max(a["runs"] for a in agg.values())
    print(f"\n{poses} poses, {nruns} runs (SA/DA/ghost pooled over all runs, coverage the mean; worst run in brackets;"
          " ms/scan: the fusion's CPU time)\n")
    print("| variant | SA % | DA % | AA % | ghost % | coverage % | seen twice % | within near % | ms/scan |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in order:
        a = agg[name]; k = a["k"]; n = a["runs"]
        sa = k["kept_static"] / max(1, k["stitched_static"])
        da = 1 - k["kept_dynamic"] / max(1, k["stitched_dynamic"])
        ghost = k["output_ghost"] / max(1, k["points"])
        print(f"| {name} | {100*sa:.2f} ({100*a['min_sa']:.2f}) | {100*da:.1f} | {100*math.sqrt(sa*da):.1f} | "
              f"{100*ghost:.3f} ({100*a['max_ghost']:.3f}) | {100*k['cov_sum']/n:.1f} ({100*a['min_cov']:.1f}) | "
              f"{100*k['cov2_sum']/n:.1f} ({100*a['min_cov2']:.1f}) | {100*k['covn_sum']/n:.1f} ({100*a['min_covn']:.1f}) | {k['ms']/n:.1f} |")
PY
