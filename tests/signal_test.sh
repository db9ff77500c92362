#!/usr/bin/env bash
# A signal mid-run leaves no output file and no temporary file beside it
# (docs/reliability.md): SIGINT, SIGTERM and SIGHUP to `onb accuracy`, SIGINT
# to `onb frames` (as Ctrl-C reaches a terminal's foreground job), SIGTERM to
# `onb bench`.
#
# No fixed sleep: each signal is sent as soon as the output's temporary file
# exists. Every command installs its handlers before it creates that file
# (accuracy its own SIGINT handler too), so the signal cannot land before the
# handler, however slow the start; and each run is far longer than the time
# the signal takes to arrive (1e10 samples, 5e7 vectors, a full benchmark),
# so it cannot finish first, however fast the machine.
# Usage: signal_test.sh <path to onb>
set -u
onb=$1
# shellcheck source=lib.sh
. "$(dirname "$0")/lib.sh"
lib_init signals

# Whether process $1 is still running (not ended, nor ended and unreaped).
running() {
    local state
    state=$(cut -d' ' -f3 "/proc/$1/stat" 2>/dev/null)
    [ -n "$state" ] && [ "$state" != Z ]
}

# Waits (up to 60 s) until file $1 exists; fails early if process $2 is gone.
wait_for_file() {
    for _ in $(seq 6000); do
        [ -e "$1" ] && return 0
        running "$2" || return 1
        sleep 0.01
    done
    return 1
}

# Waits for process $1 to end, killing it after 60 s; its exit status. (A
# polling loop, not a watchdog subshell: a subshell killed right after its
# fork may still run this script's EXIT trap and remove the work folder.)
wait_bounded() {
    local pid=$1
    for _ in $(seq 6000); do
        running "$pid" || break
        sleep 0.01
    done
    running "$pid" && kill -KILL "$pid"
    wait "$pid" 2>/dev/null
}

# signal_run <name> <signal> <expected exit> <output> <stderr pattern or ''> -- <command...>
# With $feed set, its output is the command's stdin.
feed=""
signal_run() {
    local name=$1 sig=$2 code=$3 out=$4 pattern=$5
    shift 6
    rm -rf "$out" "$out.onb-partial" err.txt
    if [ -n "$feed" ]; then
        "$@" < <(bash -c "$feed") >/dev/null 2>err.txt &
    else
        "$@" </dev/null >/dev/null 2>err.txt &
    fi
    local pid=$!
    if ! wait_for_file "$out.onb-partial" "$pid"; then
        kill -KILL "$pid" 2>/dev/null
        wait "$pid"
        bad "$name: no $out.onb-partial appeared ($(head -c 200 err.txt))"
        return
    fi
    kill "-$sig" "$pid"
    wait_bounded "$pid"
    local rc=$?
    if [ "$rc" -ne "$code" ]; then bad "$name: exit $rc, expected $code ($(head -c 200 err.txt))"; return; fi
    if [ -e "$out" ] || [ -e "$out.onb-partial" ]; then bad "$name: left $(ls "$out"*)"; return; fi
    if [ -n "$pattern" ] && ! grep -q -- "$pattern" err.txt; then bad "$name: stderr '$(head -c 200 err.txt)' lacks '$pattern'"; return; fi
    ok
}

# A shell runs a background job with SIGINT ignored; `env --default-signal`
# gives it the default disposition a terminal's foreground job has.
fg=(env --default-signal=INT)

signal_run "accuracy SIGINT" INT 130 a.json "accuracy interrupted; no results written" -- \
    "${fg[@]}" "$onb" accuracy --samples 1e10 --method branchless --json a.json
signal_run "accuracy SIGTERM" TERM 143 a.json "" -- "$onb" accuracy --samples 1e10 --method branchless --json a.json
signal_run "accuracy SIGHUP" HUP 129 a.json "" -- "$onb" accuracy --samples 1e10 --method branchless --json a.json
# From a pipe, as a user streams a large file: the output's temporary file
# appears once the device is open, with the first chunk on its way.
feed="yes '0.6 0.8 0' | head -n 50000000"
signal_run "frames SIGINT" INT 130 f.txt "" -- "${fg[@]}" "$onb" frames --input /dev/stdin --output f.txt
feed=""
signal_run "bench SIGTERM" TERM 143 b.json "" -- "$onb" bench --no-cpu --json b.json
# onb render writes many images: they go to rint.onb-partial/ and move into
# rint/ only once all are written, so a signal leaves neither folder.
for sig in INT:130 TERM:143 HUP:129; do
    signal_run "render SIG${sig%:*}" "${sig%:*}" "${sig#*:}" rint "render interrupted; no images written" -- \
        "${fg[@]}" "$onb" render --out rint --json rint.json
    ls rint.json* >/dev/null 2>&1 && bad "render SIG${sig%:*}: left $(ls rint.json*)"
done
feed="yes '0 0 1 1 0 0 1' | head -n 20000000"
signal_run "pack SIGINT" INT 130 p.txt "" -- "${fg[@]}" "$onb" pack --input /dev/stdin --output p.txt
feed="yes 0x3f800000 | head -n 20000000"
signal_run "unpack SIGINT" INT 130 u.txt "" -- "${fg[@]}" "$onb" unpack --input /dev/stdin --output u.txt
feed=""
signal_run "disc SIGINT" INT 130 d.json "" -- "${fg[@]}" "$onb" disc --side 4096 --json d.json
signal_run "seams SIGTERM" TERM 143 s.json "" -- "$onb" seams --width 2880 --height 1441 --json s.json
signal_run "bad-inputs SIGHUP" HUP 129 bi.json "" -- "$onb" bad-inputs --unit-count 268435456 --json bi.json

# A process started with SIGINT ignored (a script's background job, as here
# without env --default-signal) keeps it ignored: accuracy runs on until
# SIGTERM; render finishes and writes everything.
rm -f a.json a.json.onb-partial
"$onb" accuracy --samples 1e10 --method branchless --json a.json </dev/null >/dev/null 2>err.txt &
pid=$!
if wait_for_file a.json.onb-partial "$pid"; then
    kill -INT "$pid"
    sleep 1
    if running "$pid"; then ok; else bad "accuracy with SIGINT ignored stopped on SIGINT ($(head -c 200 err.txt))"; fi
fi
kill -TERM "$pid" 2>/dev/null
wait_bounded "$pid"
rm -rf rint rint.json
"$onb" render --out rint --size 64 --json rint.json </dev/null >/dev/null 2>err.txt &
pid=$!
wait_for_file rint.onb-partial "$pid" && kill -INT "$pid"
wait_bounded "$pid"
rc=$?
if [ "$rc" -eq 0 ] && [ -s rint/sheet.png ] && [ -s rint.json ]; then ok; else
    bad "render with SIGINT ignored: exit $rc, $(ls rint 2>/dev/null | wc -l) files ($(head -c 200 err.txt))"
fi

lib_summary
