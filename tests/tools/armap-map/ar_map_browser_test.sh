#!/usr/bin/env bash
# The AR Map end to end in a real browser (issue 11): a 25 s office walk with two captures
# (seed 2, never used to choose a parameter) simulated with its lens images, mapped by armap-map
# (mesh, depth maps, armap.json, report.html), evaluated by armap-eval (which rewrites the page
# with its tables), then report.html opened in headless Chromium: every image loads, every link
# exists; the depth maps meet the issue's targets against the simulator's true depth; and Debian's
# COLMAP reads the colmap/ export (model_analyzer; model_converter to binary and back), giving
# back the same poses, with cameras at the images' own size.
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
status=0
python3 "$(dirname "$0")/report_browser_check.py" "$work/ar-map" --min-images 17 || status=$?
[ "$status" -eq 0 ] || [ "$status" -eq 77 ] || exit "$status"

if ! command -v colmap > /dev/null; then
  echo "SKIP: no colmap (apt-get install colmap)"
  exit 77
fi
model=$work/ar-map/colmap
colmap model_analyzer --path "$model" 2>&1 | tee "$work/analyzer.txt"
grep -q "^Cameras: 4$" "$work/analyzer.txt"
grep -q "^Registered images: 8$" "$work/analyzer.txt"
mkdir -p "$work/bin" "$work/txt"
colmap model_converter --input_path "$model" --output_path "$work/bin" --output_type BIN
colmap model_converter --input_path "$work/bin" --output_path "$work/txt" --output_type TXT
python3 - "$model" "$work/txt" "$work/ar-map/depth" <<'PY'
import os, struct, sys
ours, back, depth = sys.argv[1:]
def images(d):
    rows = [l.split() for l in open(os.path.join(d, "images.txt")) if l.strip() and not l.startswith("#")]
    return {r[9]: [float(v) for v in r[1:8]] for r in rows if len(r) == 10}
def cameras(d):
    rows = [l.split() for l in open(os.path.join(d, "cameras.txt")) if l.strip() and not l.startswith("#")]
    return {int(r[0]): (r[1], int(r[2]), int(r[3]), [float(v) for v in r[4:]]) for r in rows}
a, b = images(ours), images(back)
assert a.keys() == b.keys() and len(a) == 8, (sorted(a), sorted(b))
worst = max(abs(x - y) for k in a for x, y in zip(a[k], b[k]))
print(f"colmap read back {len(b)} images, largest pose difference {worst:.2e}")
assert worst < 1e-9, worst
ca, cb = cameras(ours), cameras(back)
assert ca.keys() == cb.keys() and len(ca) == 4
for k, (model, w, h, params) in ca.items():
    assert model == "OPENCV_FISHEYE" and cb[k][0] == model and (cb[k][1], cb[k][2]) == (w, h)
    assert max(abs(x - y) for x, y in zip(params, cb[k][3])) < 1e-9
    png = open(os.path.join(depth, "1", f"lens{k - 1}.png"), "rb").read(24)  # IHDR: the image's own size
    pw, ph = struct.unpack(">II", png[16:24])
    assert (w, h) == (pw, ph), (k, w, h, pw, ph)
print("colmap: cameras at the images' size, poses and intrinsics read back unchanged")
PY
exit "$status"
