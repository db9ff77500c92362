#!/usr/bin/env bash
# Every result the charts need, then the charts: runs `onb disc`, `onb seams`,
# `onb bad-inputs`, `onb pack-accuracy --peers` and, where this build has it, `onb accuracy` (one run per
# generator) into RESULTS, then tools/charts.py into CHARTS. Timings depend on the machine, so
# `onb bench` (unless BENCH=0) goes to RESULTS/<machine>/bench-lavapipe.json, <machine> being the
# JSON's machine.slug (CPU model, vector ISA, CPU count), and, where `onb devices` lists SwiftShader,
# a second run on it to RESULTS/<machine>/bench-swiftshader.json: results from several machines
# and drivers stand side by side, and the speed chart draws one group of panels per (machine,
# driver). The precision results are bit-exact on lavapipe whatever the CPU, so they stay in RESULTS.
#
#   tools/make_results.sh [BUILD_DIR] [RESULTS] [CHARTS]
#   defaults: build, docs/results, docs/charts
#
# Environment: ONB_DEVICE (--device, default lavapipe), ACCURACY_SAMPLES
# (default 1e8; the paper's 1e9 takes a long while on lavapipe),
# ACCURACY_GENERATORS (default "double float-angles gaussian"), BENCH (1: run `onb bench`, 4-8 min
# on a 2-core VM; 0: skip it), BENCH_ARGS (extra flags for it, e.g. --quick), SWIFTSHADER_BENCH_ARGS
# (default "--quick --no-cpu --no-alu": SwiftShader streams ~80x slower than lavapipe, so the full sizes would
# take hours; the CPU loops are the machine's, timed once in the lavapipe run; its ALU nets are below its
# noise: docs/drivers.md).
# PRECISION (1: the precision runs; 0: skip them, as above).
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
# The method records (labels, colours, order) that every chart reads.
"$onb" methods --json "$results/methods.json" >/dev/null

run() { echo "+ onb $*" >&2; "$onb" "$@" "${device[@]}"; }

# The precision results are the same bits on every machine: PRECISION=0 skips them (a new
# machine's bench only).
if [ "${PRECISION:-1}" != 0 ]; then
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
fi

# bench_into DRIVER FATAL FLAGS...: `onb bench` on DRIVER into RESULTS/<machine>/bench-DRIVER.json.
# A refusal by the bench's guard (exit 4, "physically impossible": noise on a busy machine) is
# retried twice and said, as tools/gpu-results.sh does. A failure then stops the script if FATAL
# is 1; with 0 it is said and the run is left out (an older file of that driver stays).
bench_into() {
    local driver=$1 fatal=$2 tmp machine attempt rc
    shift 2
    tmp=$(mktemp "$results/.bench.XXXXXX")
    for attempt in 1 2 3; do
        echo "+ onb bench $* --device $driver" >&2
        rc=0
        "$onb" bench "$@" --device "$driver" --json "$tmp" 2>"$tmp.err" || rc=$?
        cat "$tmp.err" >&2
        [ "$rc" -eq 4 ] && [ "$attempt" -lt 3 ] || break
        echo "make_results.sh: $driver bench attempt $attempt refused its figures (machine too busy?), again" >&2
    done
    rm -f "$tmp.err"
    if [ "$rc" -ne 0 ]; then
        rm -f "$tmp"
        echo "make_results.sh: onb bench --device $driver failed (exit $rc); no new bench-$driver.json" >&2
        if [ "$fatal" = 1 ]; then exit 1; fi
        return 0
    fi
    machine=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["machine"]["slug"])' "$tmp")
    mkdir -p "$results/$machine"
    mv "$tmp" "$results/$machine/bench-$driver.json"
    echo "make_results.sh: $driver bench figures in $results/$machine/" >&2
}

if [ "${BENCH:-1}" != 0 ]; then
    # shellcheck disable=SC2086 # the *_ARGS are lists of flags
    bench_into "${ONB_DEVICE:-lavapipe}" 1 ${BENCH_ARGS:-}
    if [ "${ONB_DEVICE:-lavapipe}" = swiftshader ]; then
        :  # the run above was SwiftShader's
    elif "$onb" devices 2>/dev/null | grep -q -- "--device swiftshader"; then
        # Not fatal: SwiftShader is the second driver.
        # shellcheck disable=SC2086
        bench_into swiftshader 0 ${SWIFTSHADER_BENCH_ARGS:---quick --no-cpu --no-alu}
    else
        echo "make_results.sh: onb devices lists no SwiftShader (chromium-common); its bench is left out" >&2
    fi
fi

/usr/bin/python3 "$here/tools/charts.py" --results "$results" --out "$charts"
