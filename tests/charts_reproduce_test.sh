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
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
failed=0
"$python" "$repo/tools/charts.py" --results "$repo/docs/results" --out "$out" >"$out/written.txt" 2>"$out/stderr.txt" ||
    { echo "FAIL: charts.py: $(cat "$out/stderr.txt")"; exit 1; }
n=0
for f in "$out"/*; do
    name=$(basename "$f")
    case $name in stderr.txt | written.txt) continue ;; esac
    n=$((n + 1))
    if ! cmp -s "$f" "$repo/docs/charts/$name"; then echo "FAIL: docs/charts/$name differs from what charts.py draws"; failed=1; fi
done
[ "$n" -ge 5 ] || { echo "FAIL: charts.py drew only $n files"; failed=1; }
if ! grep -q "no inputs in .*tools/make_results.sh writes them" "$out/stderr.txt"; then
    echo "FAIL: charts.py does not say what makes the missing inputs: $(cat "$out/stderr.txt")"
    failed=1
fi
echo "charts_reproduce: $n files compared"
exit $failed
