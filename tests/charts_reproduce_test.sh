#!/usr/bin/env bash
# The README's redraw-only command reproduces the committed charts: every file
# tools/charts.py draws from the committed docs/results is byte for byte the
# one in docs/charts (issue 26: a shown command either writes outside the tree
# or gives back what is committed). The disc and seam charts need .npy grids
# that are not committed; they are skipped, and said to be.
# Usage: charts_reproduce_test.sh <repo> <python3 with matplotlib>
set -u
repo=$1
python=$2
# shellcheck source=lib.sh
. "$(dirname "$0")/lib.sh"
lib_init charts_reproduce
out=$work/charts
mkdir "$out"
if ! "$python" "$repo/tools/charts.py" --results "$repo/docs/results" --out "$out" >written.txt 2>stderr.txt; then
    bad "charts.py: $(cat stderr.txt)"
    lib_summary
    exit 1
fi
n=0
for f in "$out"/*; do
    name=$(basename "$f")
    n=$((n + 1))
    if cmp -s "$f" "$repo/docs/charts/$name"; then ok; else bad "docs/charts/$name differs from what charts.py draws"; fi
done
if [ "$n" -ge 5 ]; then ok; else bad "charts.py drew only $n files"; fi
if grep -q "no inputs in .*tools/make_results.sh writes them" stderr.txt; then ok; else
    bad "charts.py does not say what makes the missing inputs: $(cat stderr.txt)"
fi
echo "charts_reproduce: $n files compared"
lib_summary
