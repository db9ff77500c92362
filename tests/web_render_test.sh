#!/usr/bin/env bash
# web/index.html's live view against `onb render` (issue 22): the page logs
# `onb render: <adapter>, <ms> ms per frame` after its first frame, then
# (with ?seams) onb render's seam figures of the b1 field, computed over the
# page's own pixels read back from WebGPU, for every method and both views.
# Each must be within 0.06 of `onb render --json`'s for the same method, view
# and size (largest colour jump between vertically adjacent pixels across the
# centre row, and elsewhere). So a page that draws another method, another
# view or another field fails: the seams differ by 0.4 to 1.
# The exceptions, measured: the centre figure of hughes-moller (side) and
# stark (side, below). On the page's ray-cast sphere the four pixels around
# the image centre have |x| = |z| (side) or |x| = |y| (below) exactly, a tie
# these methods break alike in both rows (jump 0.00), while onb render's
# tessellated normals break it (0.50). Their `elsewhere` figure is held.
# Then real screenshots (tools/web_screenshot.py, the canvas alone, taken
# after the page's `onb render:` line) of the b1 field of branchless from the
# side and hughes-moller from below: inside 0.95 of the sphere's radius each
# pixel must be within 2/255 of onb render's b1 PNG of the same method and
# view (measured: 1/255 at most; another method differs by 0.9 to 1).
# Usage: web_render_test.sh <repo root> <onb> <python3>
set -euo pipefail
root=$1 onb=$2 py=$3
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init web_render_test
dir=$work
command -v chromium >/dev/null || { echo "chromium: not installed" >&2; [ "${ONB_WGSL_REQUIRED:-0}" = 1 ] && exit 2; exit 77; }
"$onb" render --method all --view both --size 256 --out "$dir/png" --json "$dir/render.json" >/dev/null
"$py" "$root/tests/web_test.py" "$root" "seams&size=256&method=continuous" "onb seams: " "onb seams: " \
    --also "onb render: " --timeout 120 | tee "$dir/page.txt"
"$py" - "$dir/render.json" "$dir/page.txt" <<'PY'
import json, re, sys
render = json.load(open(sys.argv[1]))
want = {(r["method"], r["view"]): (r["seam"]["centre"], r["seam"]["elsewhere"]) for r in render["results"]}
line = [l for l in open(sys.argv[2]) if "onb seams: " in l][0]
got = {(m, v): (float(c), float(e)) for m, v, c, e in re.findall(r"([\w-]+)/(\w+)=([\d.]+),([\d.]+)", line)}
tie = {("hughes-moller", "side"), ("stark", "side"), ("stark", "below")}
bad = []
for key, (wc, we) in sorted(want.items()):
    if key not in got:
        bad.append(f"{key}: not in the page's line")
        continue
    gc, ge = got[key]
    if abs(ge - we) > 0.06 or (key not in tie and abs(gc - wc) > 0.06):
        bad.append(f"{key[0]} {key[1]}: page centre {gc:.3f} elsewhere {ge:.3f}, onb render {wc:.3f} {we:.3f}")
print("\n".join(bad) or f"web_render_test: {len(want)} method/view seams within 0.06 of onb render")
sys.exit(1 if bad else 0)
PY
for case in branchless/side hughes-moller/below; do
    method=${case%/*} view=${case#*/}
    "$py" "$root/tools/web_screenshot.py" "field&method=$method&view=$view&size=256" "onb render: " \
        "$dir/$method-$view.png" --element view --timeout 120
    "$py" - "$dir/$method-$view.png" "$dir/png/${method}_${view}_b1.png" <<'PY'
import sys
import matplotlib.image as mpimg
import numpy as np
shot, want = ((mpimg.imread(p)[..., :3] * 255).round() for p in sys.argv[1:3])
if shot.shape != want.shape:
    sys.exit(f"screenshot {shot.shape} against onb render's {want.shape}")
n = shot.shape[0]
y, x = np.mgrid[0:n, 0:n] + 0.5
inside = (x - n / 2) ** 2 + (y - n / 2) ** 2 <= (0.95 * 0.9 * n / 2) ** 2
d = np.abs(shot - want).max(axis=2)[inside]
print(f"web_render_test: {sys.argv[1]}: largest difference from onb render {d.max():.0f}/255 over {d.size} pixels")
sys.exit(1 if d.max() > 2 else 0)
PY
done
