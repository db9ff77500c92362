#!/usr/bin/env bash
# onb accuracy's progress bar, on a terminal (script(1) gives it one): its
# last state ends its line, so the report starts on a line of its own (it
# used to print "100.0%  3 sonb accuracy on ...").
# Usage: progress_test.sh ONB
set -u
onb=$1
# shellcheck source=lib.sh
. "$(dirname "$0")/lib.sh"
lib_init progress
out=$work/out.txt
# Long enough (> 1 s) for the bar to show on lavapipe. Each check needs the
# one before it: the first failure ends the test.
if ! script -qec "$onb accuracy --samples 2e8 --method branchless" /dev/null >"$out" 2>&1; then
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
