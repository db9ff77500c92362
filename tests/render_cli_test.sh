#!/usr/bin/env bash
# `onb render` as a user runs it: the files it writes, its JSON, and one line
# with exit code 2 and nothing written for each user error.
# Usage: render_cli_test.sh <onb binary> <python3>
set -u
onb=$1
python=$2
# shellcheck source=lib.sh
. "$(dirname "$0")/lib.sh"
lib_init "render cli"
# A failed render leaves nothing for the checks after it: stop there.
fail() {
    bad "$*"
    lib_summary
    exit 1
}

"$onb" render --size 64 --method branchless --view side --out "$work/out" --json "$work/r.json" --validation \
    >"$work/stdout" 2>"$work/stderr" || fail "render exited $? ($(cat "$work/stderr"))"
if [ -s "$work/stderr" ]; then bad "render wrote to stderr: $(cat "$work/stderr")"; else ok; fi
for f in branchless_side.png branchless_side_b1.png sheet.png; do
    if [ -s "$work/out/$f" ]; then ok; else bad "no $f"; fi
done
if [ "$(ls "$work/out" | wc -l)" -eq 3 ]; then ok; else bad "unexpected files: $(ls "$work/out")"; fi
if "$python" - "$work/r.json" <<'PY'; then ok; else bad "JSON"; fi
import json, sys
j = json.load(open(sys.argv[1]))
assert j["size"] == 64 and j["frames"] == "per-pixel", j
(r,) = j["results"]
assert r["method"] == "branchless" and r["view"] == "side", r
assert r["frames"]["pass"] and r["frames"]["pixels"] > 2000, r
assert r["seam"]["centre"] > 0.5 > r["seam"]["elsewhere"], r
assert r["files"] == ["branchless_side.png", "branchless_side_b1.png"] and j["sheet"] == "sheet.png", j
assert j["validation_messages"] == 0, j
PY
# PNG header: IHDR width and height (big-endian at bytes 16..23).
size=$(od -An -tx1 -j16 -N8 "$work/out/branchless_side.png" | tr -d ' \n')
if [ "$size" = "0000004000000040" ]; then ok; else bad "PNG size field $size, not 64x64"; fi

# --frames packed: the vertex stage's decoded frames in the JSON.
"$onb" render --size 64 --frames packed --method continuous --view below --out "$work/packed" \
    --json "$work/p.json" --validation >"$work/stdout" 2>"$work/stderr" || fail "packed render exited $?"
if "$python" - "$work/p.json" <<'PY'; then ok; else bad "packed JSON"; fi
import json, sys
j = json.load(open(sys.argv[1]))
assert j["frames"] == "packed", j
(r,) = j["results"]
v = r["vertex_frames"]
assert v["pass"] and v["unwritten"] == 0 and v["points"] == 257 * 512, v
assert j["validation_messages"] == 0, j
PY

usage() { # <what> <args...>: exit 2, one line on stderr, no --out folder, no JSON
    local what=$1; shift
    expect_error "$what" 2 "" --absent "$work/bad" -- render "$@"
    if ls "$work" | grep -q '^bad.json'; then bad "$what: left a JSON file"; fi
}
usage "bad view" --view up --out "$work/bad" --json "$work/bad.json"
usage "bad method" --method nope --out "$work/bad" --json "$work/bad.json"
usage "odd size" --size 63 --out "$work/bad" --json "$work/bad.json"
usage "tiny size" --size 8 --out "$work/bad"
usage "bad frames" --frames float --out "$work/bad"
usage "no --out" --size 64
usage "json in a missing folder" --out "$work/bad" --json "$work/none/bad.json"
touch "$work/file"
"$onb" render --size 64 --out "$work/file/sub" >"$work/stdout" 2>"$work/stderr"
if [ $? -eq 2 ]; then ok; else bad "--out under a file: not exit 2"; fi
if grep -q -- "--out" "$work/stderr"; then ok; else bad "--out under a file: message does not name the flag"; fi
lib_summary
