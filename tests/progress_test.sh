#!/usr/bin/env bash
# onb accuracy's progress bar, on a terminal (script(1) gives it one): its
# last state ends its line, so the report starts on a line of its own (it
# used to print "100.0%  3 sonb accuracy on ...").
# The bar shows once a run has lasted 1 s, so the run is sized from probes on
# this host: the start-up cost (1000 samples), then samples doubled until the
# sampling itself lasts 1.25 s; the run on the terminal takes twice that.
# Usage: progress_test.sh ONB
set -u
onb=$1
# shellcheck source=lib.sh
. "$(dirname "$0")/lib.sh"
lib_init progress
out=$work/out.txt
seconds() { # <samples>: wall time of a run without a terminal
    local t0 t1
    t0=$(date +%s.%N)
    "$onb" accuracy --samples "$1" --method branchless >/dev/null 2>&1 || { echo "FAIL: probe of $1 samples"; exit 1; }
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }'
}
startup=$(seconds 1000)
samples=$((1 << 20))
while :; do
    t=$(seconds $samples)
    awk -v t="$t" -v s="$startup" 'BEGIN { exit !(t - s >= 1.25) }' && break
    samples=$((samples * 2))
    [ $samples -le $((1 << 38)) ] || { echo "FAIL: 2^38 samples took under 1.25 s?"; exit 1; }
done
samples=$((samples * 2))
echo "start-up ${startup} s; $((samples / 2)) samples took ${t} s; the run takes $samples"
# Each check needs the one before it: the first failure ends the test.
if ! script -qec "$onb accuracy --samples $samples --method branchless" /dev/null >"$out" 2>&1; then
    cat "$out"
    bad "run"
elif ! tr '\r' '\n' <"$out" | grep -q '100.0%'; then
    bad "the bar never showed"
    cat -A "$out" | head -3
# The report's first line must start a line: preceded by a newline, not by the bar.
elif grep -q '[0-9] sonb accuracy' "$out" || ! grep -q '^onb accuracy on' "$out"; then
    bad "the report does not start on its own line"
    cat -A "$out" | head -3
else
    ok
fi
lib_summary
