#!/usr/bin/env bash
# onb check and onb bad-inputs stream a long set in chunks (study::stream_chunk,
# 2^21 normals): doubling the count past one chunk must not grow the peak
# memory (GNU time's maximum resident set). Before, every normal and both its
# frames stayed in memory, 60 B each: +120 MB here. And a count that cannot
# fit is refused up front, naming the largest that does.
# Usage: bounded_memory_test.sh <onb>
set -u
onb=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init bounded_memory
peak=0
measure() { # COMMAND...: its peak resident set in KB, in $peak
    peak=0
    if /usr/bin/time -f '%M' -o peak.txt "$@" >/dev/null 2>err.txt; then peak=$(tail -1 peak.txt); else
        bad "$*: $(head -3 err.txt)"
    fi
}
grows() { # NAME COMMAND-WITH-COUNT-LAST...: the peak at one chunk and at two
    local name=$1 at_one at_two
    shift
    measure "$@" $((1 << 21)) && at_one=$peak
    measure "$@" $((1 << 22)) && at_two=$peak
    echo "$name: peak $((at_one / 1024)) MB at one chunk, $((at_two / 1024)) MB at two"
    if [ "$at_one" -gt 0 ] && [ $(((at_two - at_one) / 1024)) -lt 40 ]; then ok; else
        bad "$name: peak memory grew from $((at_one / 1024)) to $((at_two / 1024)) MB with the count"
    fi
}
grows check "$onb" check --language glsl --count
grows bad-inputs "$onb" bad-inputs --method branchless --unit-count
expect_error "pack-accuracy beyond what fits" 2 "10000000" -- pack-accuracy --samples 1e9
# onb bench must keep its buffers resident (they are what it streams), 190 B
# a normal: the largest --count, 2^28 (51 GB), is refused up front on any
# machine with less than twice that available, naming the count that fits.
available_kb=$(awk '/^MemAvailable:/ {print $2}' /proc/meminfo)
if [ $((available_kb * 1024 / 2)) -lt $(((1 << 28) * 190)) ]; then
    fits=$((available_kb * 1024 / 2 / 190))
    expect_error "bench beyond what fits" 2 "onb bench keeps about 190 B a normal resident" -- \
        bench --count 268435456 --no-cpu
    grep -Eq "at most [0-9]+ normals fit" stderr.txt && ok || bad "bench's refusal names no count: $(cat stderr.txt)"
    said=$(grep -Eo "at most [0-9]+" stderr.txt | grep -Eo "[0-9]+")
    # Within 5 % of what this test reckons: the memory moved a little between the two readings.
    [ -n "$said" ] && [ $((said / 100 * 95 / 100 * 100)) -le "$fits" ] && [ $((fits / 100 * 95 / 100 * 100)) -le "$said" ] && ok ||
        bad "bench says ${said:-nothing} normals fit, this test reckons $fits"
else
    echo "bounded_memory: this machine has over 102 GB available; bench's refusal is not tried"
fi
lib_summary
