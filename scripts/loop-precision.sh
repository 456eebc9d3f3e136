#!/usr/bin/env bash
# Loop-closure verification on simulated walks (core/loop/README.md): for every scene x seed,
# simulate (each scene for its own duration: long enough to revisit its places), run the odometry,
# then build/bench/loop/loop_precision with wrong candidates injected; one JSON and one text report
# per run under OUT, and a markdown table of precision and recall per run.
#   scripts/loop-precision.sh [--out DIR] [--seeds "1 2"] [--scenes "office twin_rooms"] [--inject N]
#                             [--build DIR] [-- BENCH_OPTIONS...]
set -euo pipefail
cd "$(dirname "$0")/.."

out=out/loop-precision
seeds="1 2"
scenes="office corridor_ring campus twin_rooms repeating_bays"
inject=20
build=build
bench_options=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --scenes) scenes="$2"; shift 2 ;;
    --inject) inject="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --) shift; bench_options=("$@"); break ;;
    *) echo "loop-precision.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
# The walk each scene needs to revisit its places: campus closes its first loop at ~196 s, the twin
# rooms' and the car park's laps take 75-100 s.
duration_of() {
  case "$1" in
    campus) echo 220 ;;
    twin_rooms) echo 180 ;;
    repeating_bays) echo 200 ;;
    *) echo 120 ;;
  esac
}
sim="$build/tools/armap-sim"
odom="$build/tools/armap-odom"
bench="$build/bench/loop/loop_precision"
for exe in "$sim" "$odom" "$bench"; do
  [[ -x "$exe" ]] || { echo "loop-precision.sh: $exe not built" >&2; exit 1; }
done
mkdir -p "$out"
for scene in $scenes; do
  for seed in $seeds; do
    run="$out/$scene-seed$seed"
    if [[ ! -f "$run/bundle/manifest.json" ]]; then
      rm -rf "$run/bundle"
      "$sim" --scene "$scene" --seed "$seed" --duration "$(duration_of "$scene")" --no-map --out "$run/bundle" \
        --quiet >/dev/null
    fi
    if [[ ! -f "$run/odom/trajectory.tum" ]]; then
      "$odom" "$run/bundle" -o "$run/odom" --no-map --quiet >/dev/null
    fi
    echo "== $scene seed $seed" >&2
    status=0
    "$bench" "$run/bundle" "$run/odom" --inject-wrong "$inject" --json "$run/loops.json" --rows \
      "${bench_options[@]}" > "$run/report.txt" || status=$?
    grep -v '^ *[0-9]' "$run/report.txt" >&2 || true
    [[ $status -le 3 ]] || exit "$status"   # 3: a wrong loop was accepted (reported in the table)
  done
done
python3 - "$out" <<'PY'
import json, pathlib, sys
print("| run | submaps | odometry candidates | true revisits | injected | accepted | wrong | precision | recall | verify s |")
print("|---|---|---|---|---|---|---|---|---|---|")
for f in sorted(pathlib.Path(sys.argv[1]).glob("*/loops.json")):
    s = json.loads(f.read_text())["score"]
    print("| %s | %d | %d | %d | %d | %d | %d | %.3f | %.3f | %.2f |" % (
        f.parent.name, s["submaps"], s["odometry_candidates"], s["true_revisits"], s["injected"], s["accepted"],
        s["wrong"], s["precision"], s["recall"], s["verify_s"]))
PY
