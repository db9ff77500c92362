#!/usr/bin/env bash
# `onb disc`, `onb seams`, `onb bad-inputs` as a user runs them, small: they
# succeed and write what they promise; user errors exit 2 with one line and
# leave no file; then tools/charts.py turns their output (and a made-up
# accuracy file in the documented schema) into every chart and table.
# Usage: stability_cli_test.sh <onb> <python3 with matplotlib> <tools/charts.py>
set -u
onb=$1
python=$2
charts=$3
# shellcheck source=lib.sh
. "$(dirname "$0")/lib.sh"
lib_init "stability cli"

mkdir results
if "$onb" disc --side 48 --figure2-points 64 --json results/disc.json --grid results/disc.npy >disc.txt 2>&1; then ok; else bad "disc: $(cat disc.txt)"; fi
if "$onb" seams --width 48 --height 25 --json results/seams.json --map results/seams.npy >seams.txt 2>&1; then ok; else bad "seams: $(cat seams.txt)"; fi
if "$onb" bad-inputs --unit-count 4096 --json results/bad-inputs.json --markdown results/bad-inputs.md >bad.txt 2>&1; then ok; else bad "bad-inputs: $(cat bad.txt)"; fi
if "$onb" disc --method continuous --side 16 >one.txt 2>&1 && [ "$(grep -c '^continuous ' one.txt)" -eq 1 ] && [ "$(grep -c '^branchless ' one.txt)" -eq 0 ]; then ok; else bad "disc --method continuous: $(cat one.txt)"; fi
for f in disc.json disc.npy seams.json seams.npy bad-inputs.json bad-inputs.md; do
    if [ -s "results/$f" ]; then ok; else bad "results/$f missing or empty"; fi
done
# An even height has no equator row: the seam law is not measured, not failed.
if "$onb" seams --method branchless --width 16 --height 10 >even.txt 2>&1 && grep -q "nan deg" even.txt; then ok; else bad "seams --height 10: $(cat even.txt)"; fi
# The .npy shapes the charts rely on: one plane per method of the record.
"$onb" methods --json methods.json >/dev/null
if "$python" - <<'PY'
import json, numpy as np
k = len(json.load(open("methods.json"))["methods"])
d = np.load("results/disc.npy"); s = np.load("results/seams.npy")
assert d.shape == (k, 48, 48), (d.shape, k)
assert s.shape == (k, 2, 25, 48), (s.shape, k)
assert json.load(open("results/disc.json"))["order"][0] == "branchless"
PY
then ok; else bad "npy shapes"; fi

mkdir adir
expect_error "unknown method" 2 "unknown method 'nope'" --absent x.json -- disc --method nope --json x.json
expect_error "json is a folder" 2 "adir: is a directory" --absent x.npy -- seams --json adir --map x.npy --width 8 --height 5
expect_error "unwritable markdown" 2 "cannot write output" --absent x.json -- bad-inputs --json x.json --markdown no/such/dir/t.md
expect_error "side too small" 2 "side" --absent x.json -- disc --side 1 --json x.json
expect_error "delta out of range" 2 "delta" --absent x.json -- seams --delta 2 --json x.json

# Charts from those results and a made-up accuracy run, with the method
# records they read (make_results.sh writes them the same way).
if "$onb" methods --json results/methods.json >/dev/null; then ok; else bad "onb methods --json failed"; fi
cat >results/accuracy-double.json <<'JSON'
{"device": "test", "samples": 1000, "generator": "double", "methods": {
 "branchless": {"rms": 2.1e-8, "max": 1.0e-7, "negative_det": 0, "nonfinite": 0, "worst_input": [0.1, 0.2, -0.97]},
 "frisvad": {"rms": 3.9e-5, "max": 0.29, "negative_det": 1, "nonfinite": 0, "worst_input": [0.0004, 0.0004, -0.9999999]}}}
JSON
if "$python" "$charts" --results results --out charts >charts.txt 2>&1; then ok; else bad "charts.py: $(cat charts.txt)"; fi
# Every chart is a picture with its data drawn (tests/png_check.py): the
# maps (a colour per cell) mostly in colour, the plots at least partly (the
# 48x48 disc maps measured 36% chromatic pixels, the seam maps 59%, table1
# 5.2%, figure2 0.8%; an empty set of axes 0%).
png_check=$(dirname "$0")/png_check.py
# check_pngs <min size> <min share in colour> <file...>: one interpreter for
# all (matplotlib takes a second to import); one check per file.
check_pngs() {
    local size=$1 share=$2
    shift 2
    local out rc
    out=$("$python" "$png_check" --min-size "$size" --min-chromatic "$share" "$@" 2>&1)
    rc=$?
    local named=0
    for f in "$@"; do
        if grep -q "^$f: " <<<"$out"; then bad "$(grep "^$f: " <<<"$out")"; named=1; else ok; fi
    done
    if [ "$rc" -ne 0 ] && [ "$named" -eq 0 ]; then bad "png_check.py failed (exit $rc): $out"; fi
}
maps=()
for m in branchless revised frisvad hughes-moller frisvad-max stark continuous; do maps+=("charts/disc_$m.png" "charts/seams_$m.png"); done
check_pngs 400x300 0.2 "${maps[@]}"
check_pngs 800x500 0.2 charts/disc_all.png charts/seams_all.png
check_pngs 800x400 0.004 charts/figure2.png charts/table1.png
for f in seams.md bad-inputs.md table1.md; do
    if [ -s "charts/$f" ]; then ok; else bad "charts/$f missing or empty"; fi
done
if grep -q "2.91e-01" charts/table1.md && grep -q "3.90e-05" charts/table1.md; then ok; else bad "table1.md lacks the paper's or the measured figures"; fi
if "$python" "$charts" --results no-such-folder --out charts2 >/dev/null 2>&1; then bad "charts.py accepted a missing folder"; else ok; fi
# Without any input, nothing is written and it still succeeds (a missing accuracy run is fine).
mkdir empty
if "$python" "$charts" --results empty --out charts3 >/dev/null 2>&1 && [ -z "$(ls charts3)" ]; then ok; else bad "charts.py on an empty folder"; fi

lib_summary
