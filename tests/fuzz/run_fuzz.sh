#!/usr/bin/env bash
# A bounded libFuzzer run of every fuzz target: starts from the seed corpus in
# tests/fuzz/corpus/<target>/ (copied, so the tree is not changed), runs each
# target for SECONDS, fails on any crash, leak, timeout or sanitizer report, and
# prints the executions and time of each, then one summary line of every
# target's executions per second: of wall time, and of the process's own CPU
# time (user + system, by GNU time), which a loaded machine changes less. Crash inputs are kept in
# <build>/fuzz-artifacts/ to reproduce with `<build>/tests/fuzz/fuzz_X FILE`.
# Usage: run_fuzz.sh <fuzz build dir> [SECONDS per target, default 30]
set -euo pipefail
build=$(cd "$1" && pwd)
seconds=${2:-30}
here=$(cd "$(dirname "$0")" && pwd)
artifacts=$build/fuzz-artifacts
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

status=0
rates=""
for target in vectors npy cli; do
    bin=$build/tests/fuzz/fuzz_$target
    corpus=$work/$target
    mkdir -p "$corpus"
    cp "$here/corpus/$target/"* "$corpus/"
    seeds=$(find "$corpus" -type f | wc -l)
    dict=()
    [ -f "$here/$target.dict" ] && dict=(-dict="$here/$target.dict")
    log=$work/$target.log
    start=$(date +%s.%N)
    timer=()
    [ -x /usr/bin/time ] && timer=(/usr/bin/time -f '%U %S' -o "$work/$target.cpu")
    # One process, bounded time and memory; leaks are checked (ASan's default).
    if "${timer[@]}" "$bin" "$corpus" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -max_len=8192 -print_final_stats=1 -artifact_prefix="$artifacts/$target-" >"$log" 2>&1; then
        rc=0
    else
        rc=$?
    fi
    end=$(date +%s.%N)
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
    cov=$( (grep -o 'cov: [0-9]*' "$log" || true) | tail -1 | cut -d' ' -f2)
    units=$(find "$corpus" -type f | wc -l)
    elapsed=$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')
    rate=$(awk -v n="${execs:-0}" -v t="$elapsed" 'BEGIN { printf "%.0f", (t > 0 ? n / t : 0) }')
    cpu_rate="?"
    [ -s "$work/$target.cpu" ] &&
        cpu_rate=$(awk -v n="${execs:-0}" '{ t = $1 + $2; printf "%.0f", (t > 0 ? n / t : 0) }' "$work/$target.cpu")
    printf 'fuzz_%s: %s executions in %.1f s (%s per second, %s per CPU second), coverage %s edges, corpus %s seeds -> %s inputs, peak RSS %s MB, exit %s\n' \
        "$target" "${execs:-?}" "$elapsed" "$rate" "$cpu_rate" "${cov:-?}" "$seeds" "$units" "${rss:-?}" "$rc"
    rates+="${rates:+, }fuzz_$target $rate ($cpu_rate per CPU second)"
    if [ "$rc" -ne 0 ] || grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:' "$log"; then
        echo "fuzz_$target FAILED; last lines of its log:"
        tail -40 "$log"
        status=1
    fi
done
echo "fuzz: executions per second ($seconds s a target, load $(cut -d' ' -f1 /proc/loadavg)): $rates"
exit $status
