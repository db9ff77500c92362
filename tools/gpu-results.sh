#!/bin/bash
# gpu-results.sh [--device D] [--quick] [--onb BIN] [--out DIR]
#
# Everything onb measures on one Vulkan device, into one folder, with the
# charts redrawn: `onb devices`, `onb check`, `onb accuracy --samples 1e9
# --method all`, `onb bench` (and `onb render`, where this build has it).
# Writes DIR (default docs/results/<device-slug>/): devices.txt, check.txt,
# accuracy-double.json/.txt, bench.json, render.txt (+ render.json, render/), charts/, and
# commands.txt (what ran, how long each took). Under 8 minutes on a discrete
# GPU; --quick (small sizes, seconds on lavapipe) is what CI runs.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
device=""
quick=0
onb=""
out=""
while [ $# -gt 0 ]; do
    case "$1" in
    --device) device=${2:?--device needs a value}; shift 2 ;;
    --quick) quick=1; shift ;;
    --onb) onb=${2:?--onb needs a value}; shift 2 ;;
    --out) out=${2:?--out needs a value}; shift 2 ;;
    -h | --help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "gpu-results.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
done
[ -n "$onb" ] || onb="$here/build/onb"
[ -x "$onb" ] || { echo "gpu-results.sh: no onb at '$onb' (build first, or --onb BIN)" >&2; exit 2; }
python=/usr/bin/python3
[ -x "$python" ] || python=python3
dev=()
[ -z "$device" ] || dev=(--device "$device")

# The device's name, from a tiny accuracy run, for the folder's name.
probe=$(mktemp)
trap 'rm -f "$probe"' EXIT
"$onb" accuracy --samples 1000 --method branchless "${dev[@]}" --json "$probe" >/dev/null
name=$("$python" -c 'import json, sys; print(json.load(open(sys.argv[1]))["device"])' "$probe")
slug=$(printf '%s' "$name" | tr 'A-Z' 'a-z' | sed 's/[^a-z0-9]\{1,\}/-/g; s/^-//; s/-$//' | cut -c1-60)
[ -n "$out" ] || out="$here/docs/results/$slug"
mkdir -p "$out"
log="$out/commands.txt"
: >"$log"

if [ $quick -eq 1 ]; then
    check_args=(--count 4096) accuracy_samples=1e6 bench_args=(--quick ${GPU_RESULTS_BENCH_ARGS:-})
else
    check_args=() accuracy_samples=1e9 bench_args=(${GPU_RESULTS_BENCH_ARGS:-})
fi

step() { # name, output file or "-", command...
    local name=$1 file=$2
    shift 2
    local start=$SECONDS
    echo "gpu-results: $name" >&2
    if [ "$file" = "-" ]; then "$@"; else "$@" >"$file"; fi
    echo "$(( SECONDS - start )) s: $*" >>"$log"
}

step devices "$out/devices.txt" "$onb" devices
step check "$out/check.txt" "$onb" check "${check_args[@]}" "${dev[@]}"
step accuracy "$out/accuracy-double.txt" "$onb" accuracy --samples "$accuracy_samples" --method all "${dev[@]}" \
    --json "$out/accuracy-double.json"
# The bench refuses figures that noise made impossible (exit 4, "physically
# impossible"): on a busy machine that is the guard working, so such a refusal
# is retried, twice at most, and said; any other failure stops the script.
# (step returns its echo's status, so the exit code is kept in rc.)
bench_once() { "$onb" bench "${bench_args[@]}" "${dev[@]}" --json "$out/bench.json" 2>"$out/bench.err" || rc=$?; }
for attempt in 1 2 3; do
    rc=0
    step bench - bench_once
    cat "$out/bench.err" >&2
    [ "$rc" -eq 4 ] && [ "$attempt" -lt 3 ] || break
    echo "gpu-results: bench attempt $attempt refused its figures (machine too busy?), again" >&2
done
rm -f "$out/bench.err"
[ "$rc" -eq 0 ] || exit "$rc"
# `onb render` only where this build lists it (an unknown word before --help
# still prints the main help and exits 0).
if "$onb" --help | grep -qE '^  render ' && "$onb" render --help >/dev/null 2>&1; then
    step render "$out/render.txt" "$onb" render "${dev[@]}" --out "$out/render" --json "$out/render.json"
fi
step charts - "$python" "$here/tools/charts.py" --results "$out" --out "$out/charts"
echo "gpu-results: $name -> $out" >&2
