#!/usr/bin/env bash
# The AR Map end to end in a real browser (issue 11): a 25 s office walk with two captures
# (seed 2, never used to choose a parameter) simulated with its lens images, mapped by armap-map
# (mesh, depth maps, armap.json, report.html), evaluated by armap-eval (which rewrites the page
# with its tables), then report.html opened in headless Chromium: every image loads, every link
# exists; and the depth maps meet the issue's targets against the simulator's true depth.
# usage: ar_map_browser_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
"$build/tools/armap-sim" --scene office --seed 2 --duration 25 --map-spacing 0.05 --out "$work/bundle" --quiet
"$build/tools/armap-map" "$work/bundle" -o "$work/ar-map" --quiet
"$build/tools/armap-eval" "$work/bundle" "$work/ar-map" --quiet > "$work/eval.txt"
grep -E "^depth|^images" "$work/eval.txt"
python3 - "$work/ar-map/eval.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))["depth"]
print(f"depth: {d['maps']} maps, median {d['abs_error_m']['median'] * 1000:.1f} mm, "
      f"{d['share_within_10cm'] * 100:.1f} % within 10 cm, {d['share_invented'] * 100:.2f} % invented")
assert d["maps"] == 8, d["maps"]  # two captures, four lenses each
assert d["abs_error_m"]["median"] < 0.02, d
assert d["share_within_10cm"] >= 0.95, d
assert d["share_invented"] < 0.01, d
PY
python3 "$(dirname "$0")/report_browser_check.py" "$work/ar-map" --min-images 17
