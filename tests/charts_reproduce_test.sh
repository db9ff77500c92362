#!/usr/bin/env bash
# The README's redraw-only command reproduces the committed charts: every file
# tools/charts.py draws from the committed docs/results shows what the one in
# docs/charts shows (tests/shown_compare.py: pixels within a stated tolerance,
# figures to the last printed digit). Not their bytes: the committed ones were
# drawn on another CPU, and numpy's SIMD paths move the last bits of a line.
# Then the comparison itself: a chart drawn from results with a planted
# change that a reader would see (a point moved, a label changed, a series
# missing) must fail it, and one drawn from results moved by a part in 10^9
# (what another CPU does) must pass. The disc and seam charts need .npy grids
# that are not committed; they are skipped, and said to be.
# Usage: charts_reproduce_test.sh <repo> <python3 with matplotlib>
set -u
repo=$1
python=$2
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=lib.sh
. "$here/lib.sh"
lib_init charts_reproduce
compare() { "$python" "$here/shown_compare.py" "$@"; }
draw() { # RESULTS OUT: charts.py's files; its stderr in OUT.stderr
    mkdir -p "$2"
    "$python" "$repo/tools/charts.py" --results "$1" --out "$2" >"$2.written" 2>"$2.stderr"
}
if ! draw "$repo/docs/results" charts; then
    bad "charts.py: $(cat charts.stderr)"
    lib_summary
    exit 1
fi
n=0
for f in charts/*; do
    n=$((n + 1))
    if why=$(compare "$f" "$repo/docs/charts/$(basename "$f")"); then ok; else bad "charts.py draws otherwise: $why"; fi
done
if [ "$n" -ge 5 ]; then ok; else bad "charts.py drew only $n files"; fi
if grep -q "no inputs in .*tools/make_results.sh writes them" charts.stderr; then ok; else
    bad "charts.py does not say what makes the missing inputs: $(cat charts.stderr)"
fi

# plant NAME PYTHON-STATEMENT: pack-accuracy.json's peers as `rows` (DOOM
# Eternal's as `doom`), changed by the statement, drawn into NAME/.
plant() {
    mkdir -p "$1.results"
    cp "$repo/docs/results/pack-accuracy.json" "$1.results/"
    "$python" - "$1.results/pack-accuracy.json" "$2" <<'EOF'
import json, sys
path, statement = sys.argv[1], sys.argv[2]
data = json.load(open(path))
rows = data["peers"]
doom = next(r for r in rows if r["name"].startswith("DOOM"))
exec(statement)
json.dump(data, open(path, "w"))
EOF
    draw "$1.results" "$1" || bad "charts.py failed on the planted $1: $(cat "$1.stderr")"
}
plant jitter 'for r in rows: r["rotation_max_deg"] *= 1 + 1e-9'
plant moved 'doom["rotation_max_deg"] *= 1.15'
plant label 'doom["name"] = doom["name"].replace("Eternal", "Eternol")'
plant missing 'rows.remove(doom)'
for f in pack_peers.png pack_peers.md; do
    if why=$(compare "jitter/$f" "$repo/docs/charts/$f"); then ok; else bad "a 1e-9 jitter fails: $why"; fi
    for planted in moved label missing; do
        if compare "$planted/$f" "$repo/docs/charts/$f" >/dev/null; then
            bad "the planted $planted change passes the comparison of $f"
        else ok; fi
    done
done
echo "charts_reproduce: $n files compared; numpy's CPU features: ${NPY_DISABLE_CPU_FEATURES:+disabled }${NPY_DISABLE_CPU_FEATURES:-all this CPU has}"
lib_summary
