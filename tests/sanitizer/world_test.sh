#!/usr/bin/env bash
# Sanitizer builds: a block that only an unloaded library's global points to
# is reported as a leak by a plain sanitized process (the negative control,
# so the probe can fail), and not by one that carries onb's sanitizer runtime;
# and the real `onb devices` exits 0 with nothing leaked (issue 18).
# Usage: world_test.sh <unload_probe_plain> <unload_probe_kept> <held_block.so> <onb>
set -u
plain=$1 kept=$2 library=$3 onb=$4
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
lib_init "sanitizer world"

if "$plain" "$library" >/dev/null 2>"$work/plain.txt"; then
    bad "the plain probe exited 0: LeakSanitizer did not see the unloaded library's block, so this test proves nothing"
elif ! grep -q "detected memory leaks" "$work/plain.txt" || ! grep -q "128 byte" "$work/plain.txt"; then
    bad "the plain probe failed without the expected 128-byte report: $(head -3 "$work/plain.txt")"
else
    ok
fi
"$kept" "$library" >/dev/null 2>"$work/kept.txt" && ok || bad "the probe with onb's runtime exited $?: $(head -3 "$work/kept.txt")"
grep -q "LeakSanitizer" "$work/kept.txt" && bad "the probe with onb's runtime reported a leak" || ok

"$onb" devices >"$work/devices.txt" 2>&1 && ok || bad "onb devices exited $? under the sanitizers: $(grep -m3 -E 'leak|ERROR' "$work/devices.txt")"
grep -q "LeakSanitizer" "$work/devices.txt" && bad "onb devices reported a leak" || ok
lib_summary
