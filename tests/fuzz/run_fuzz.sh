#!/usr/bin/env bash
# A bounded libFuzzer run of every fuzz target: starts from the seed corpus in
# tests/fuzz/corpus/<target>/ and the corpus earlier runs grew, kept in
# <build>/fuzz-corpus/<target>/, runs each target for SECONDS, fails on any
# crash, leak, timeout or sanitizer report, and prints the executions and time
# of each, then one summary line of every target's executions per second: of
# wall time, and of the process's own CPU time (user + system, by GNU time),
# which a loaded machine changes less. Crash inputs are kept in
# <build>/fuzz-artifacts/ to reproduce with `<build>/tests/fuzz/fuzz_X FILE`.
# The tree's seeds are read, never written: libFuzzer adds what it finds to
# the first corpus folder only, the kept one. After the run that folder is
# merged down to the inputs that add coverage beyond the seeds, so it does not
# grow without bound and the next run starts from what this one found.
# Usage: run_fuzz.sh <fuzz build dir> [SECONDS per target, default 30]
set -euo pipefail
build=$(cd "$1" && pwd)
seconds=${2:-30}
here=$(cd "$(dirname "$0")" && pwd)
artifacts=$build/fuzz-artifacts
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The targets run in a scratch folder, with TMPDIR there too: none writes a
# file (fuzz_cli parses and runs nothing, fuzz_npy's file is a memfd), and
# should one ever do so, it lands in $work, not in the tree.
mkdir -p "$work/scratch"
export TMPDIR=$work/scratch
flags=(-timeout=10 -rss_limit_mb=2048 -max_len=8192)

# Leaves in `kept` only the inputs that add coverage to the tree's seeds
# (libFuzzer's -merge=1: the second folder's interesting units into the
# first, which starts as a copy of the seeds, removed again afterwards).
merge_kept() { # bin seeds kept log
    local merged=$work/merged
    rm -rf "$merged" && mkdir -p "$merged"
    cp "$2/"* "$merged/"
    if (cd "$work/scratch" && "$1" -merge=1 "${flags[@]}" "$merged" "$3") >"$4" 2>&1; then
        for s in "$2/"*; do rm -f "$merged/$(basename "$s")"; done
        rm -rf "$3" && mv "$merged" "$3"
    else
        echo "warning: merging $3 failed (kept unmerged; log: last lines below)"
        tail -5 "$4"
    fi
}

status=0
rates=""
for target in vectors npy cli; do
    bin=$build/tests/fuzz/fuzz_$target
    seeds_dir=$here/corpus/$target
    kept=$build/fuzz-corpus/$target
    mkdir -p "$kept"
    seeds=$(find "$seeds_dir" -type f | wc -l)
    found=$(find "$kept" -type f | wc -l)
    dict=()
    [ -f "$here/$target.dict" ] && dict=(-dict="$here/$target.dict")
    log=$work/$target.log
    start=$(date +%s.%N)
    timer=()
    [ -x /usr/bin/time ] && timer=(/usr/bin/time -f '%U %S' -o "$work/$target.cpu")
    # One process, bounded time and memory; leaks are checked (ASan's default).
    if (cd "$work/scratch" && "${timer[@]}" "$bin" "$kept" "$seeds_dir" "${dict[@]}" -max_total_time="$seconds" \
        "${flags[@]}" -print_final_stats=1 -artifact_prefix="$artifacts/$target-") >"$log" 2>&1; then
        rc=0
    else
        rc=$?
    fi
    end=$(date +%s.%N)
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
    cov=$( (grep -o 'cov: [0-9]*' "$log" || true) | tail -1 | cut -d' ' -f2)
    units=$(($(find "$kept" -type f | wc -l) + seeds))
    elapsed=$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')
    rate=$(awk -v n="${execs:-0}" -v t="$elapsed" 'BEGIN { printf "%.0f", (t > 0 ? n / t : 0) }')
    cpu_rate="?"
    # The last line: GNU time puts "Command exited with non-zero status" first.
    [ -s "$work/$target.cpu" ] &&
        cpu_rate=$(tail -1 "$work/$target.cpu" | awk -v n="${execs:-0}" '{ t = $1 + $2; printf "%.0f", (t > 0 ? n / t : 0) }')
    [ "$rc" -eq 0 ] && merge_kept "$bin" "$seeds_dir" "$kept" "$work/$target.merge.log"
    printf 'fuzz_%s: %s executions in %.1f s (%s per second, %s per CPU second), coverage %s edges, corpus %s seeds + %s kept -> %s inputs (%s kept in %s), peak RSS %s MB, exit %s\n' \
        "$target" "${execs:-?}" "$elapsed" "$rate" "$cpu_rate" "${cov:-?}" "$seeds" "$found" "$units" \
        "$(find "$kept" -type f | wc -l)" "$kept" "${rss:-?}" "$rc"
    rates+="${rates:+, }fuzz_$target $rate ($cpu_rate per CPU second)"
    if [ "$rc" -ne 0 ] || grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:' "$log"; then
        echo "fuzz_$target FAILED; last lines of its log:"
        tail -40 "$log"
        status=1
    fi
done
echo "fuzz: executions per second ($seconds s a target, load $(cut -d' ' -f1 /proc/loadavg)): $rates"
echo "fuzz: the grown corpus is kept in $build/fuzz-corpus/<target>/ (the next run starts from it)"
exit $status
