#!/usr/bin/env bash
# The packed-tangent-frame table and chart in one command: `onb pack-accuracy
# --peers` (every layout, reference and stress set, and the peers) into
# RESULTS/pack-accuracy.json, then tools/charts.py, whose packpeers module
# writes CHARTS/pack_peers.md and pack_peers.png.
#
#   tools/pack_peers.sh [BUILD_DIR] [RESULTS] [CHARTS]
#   defaults: build, docs/results, docs/charts; PACK_SAMPLES (default 1e6)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
results=${2:-$here/docs/results}
charts=${3:-$here/docs/charts}
[ -x "$build/onb" ] || { echo "pack_peers.sh: $build/onb not built" >&2; exit 2; }
mkdir -p "$results" "$charts"
"$build/onb" pack-accuracy --samples "${PACK_SAMPLES:-1000000}" --peers --json "$results/pack-accuracy.json" |
    tee "$results/pack-accuracy.txt"
/usr/bin/python3 "$here/tools/charts.py" --results "$results" --out "$charts"
