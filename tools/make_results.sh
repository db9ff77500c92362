#!/usr/bin/env bash
# Every result the charts need, then the charts: runs `onb disc`, `onb seams`,
# `onb bad-inputs`, `onb pack-accuracy --peers` and, where this build has it, `onb accuracy` (one run per
# generator) into RESULTS, then tools/charts.py into CHARTS. Timings depend on the machine, so
# `onb bench` (unless BENCH=0) goes to RESULTS/<machine>/bench-lavapipe.json, <machine> being the
# JSON's machine.slug (CPU model, vector ISA, CPU count): results from several machines stand side
# by side, and the speed chart draws each. The precision results are bit-exact on lavapipe whatever
# the CPU, so they stay in RESULTS.
#
#   tools/make_results.sh [BUILD_DIR] [RESULTS] [CHARTS]
#   defaults: build, docs/results, docs/charts
#
# Environment: ONB_DEVICE (--device, default lavapipe), ACCURACY_SAMPLES
# (default 1e8; the paper's 1e9 takes a long while on lavapipe),
# ACCURACY_GENERATORS (default "double float-angles gaussian"), BENCH (1: run `onb bench`, 4-8 min
# on a 2-core VM; 0: skip it), BENCH_ARGS (extra flags for it, e.g. --quick).
# A missing `onb accuracy` (or generator) is reported and skipped, not fatal.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
results=${2:-$here/docs/results}
charts=${3:-$here/docs/charts}
onb=$build/onb
samples=${ACCURACY_SAMPLES:-1e8}
generators=${ACCURACY_GENERATORS:-double float-angles gaussian}
device=()
if [ -n "${ONB_DEVICE:-}" ]; then device=(--device "$ONB_DEVICE"); fi
[ -x "$onb" ] || { echo "make_results.sh: $onb not built (cmake --build --preset default)" >&2; exit 2; }
mkdir -p "$results" "$charts"

run() { echo "+ onb $*" >&2; "$onb" "$@" "${device[@]}"; }

run disc --side 512 --json "$results/disc.json" --grid "$results/disc.npy" | tee "$results/disc.txt"
run seams --delta 1e-3 --width 720 --height 361 --json "$results/seams.json" --map "$results/seams.npy" |
    tee "$results/seams.txt"
run bad-inputs --json "$results/bad-inputs.json" --markdown "$results/bad-inputs.md" | tee "$results/bad-inputs.txt"
run pack-accuracy --peers --json "$results/pack-accuracy.json" | tee "$results/pack-accuracy.txt"

if "$onb" accuracy --help >/dev/null 2>&1; then
    for g in $generators; do
        run accuracy --samples "$samples" --method all --generator "$g" --json "$results/accuracy-$g.json" ||
            echo "make_results.sh: onb accuracy --generator $g failed; no accuracy-$g.json" >&2
    done
else
    echo "make_results.sh: this onb has no 'accuracy' subcommand; Table 1 is left out" >&2
fi

if [ "${BENCH:-1}" != 0 ]; then
    tmp=$(mktemp "$results/.bench.XXXXXX")
    # shellcheck disable=SC2086 # BENCH_ARGS is a list of flags
    run bench ${BENCH_ARGS:-} --json "$tmp" || { rm -f "$tmp"; echo "make_results.sh: onb bench failed" >&2; exit 1; }
    machine=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["machine"]["slug"])' "$tmp")
    mkdir -p "$results/$machine"
    mv "$tmp" "$results/$machine/bench-lavapipe.json"
    echo "make_results.sh: bench figures in $results/$machine/" >&2
fi

/usr/bin/python3 "$here/tools/charts.py" --results "$results" --out "$charts"
