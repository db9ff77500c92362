#!/bin/bash
# onb accuracy's progress bar, on a terminal (script(1) gives it one): its
# last state ends its line, so the report starts on a line of its own (it
# used to print "100.0%  3 sonb accuracy on ...").
# Usage: progress_test.sh ONB
set -u
onb=$1
out=$(mktemp)
trap 'rm -f "$out"' EXIT
# Long enough (> 1 s) for the bar to show on lavapipe.
script -qec "$onb accuracy --samples 2e8 --method branchless" /dev/null >"$out" 2>&1 || { cat "$out"; echo "FAIL: run"; exit 1; }
tr '\r' '\n' <"$out" | grep -q '100.0%' || { echo "SKIP-like FAIL: the bar never showed"; cat -A "$out" | head -3; exit 1; }
# The report's first line must start a line: preceded by a newline, not by the bar.
if grep -q '[0-9] sonb accuracy' "$out" || ! grep -q '^onb accuracy on' "$out"; then
    echo "FAIL: the report does not start on its own line"; cat -A "$out" | head -3; exit 1
fi
echo "progress: the bar ends its line"
