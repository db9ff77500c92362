#!/bin/bash
# compare_runs.sh ROUNDS BIN_A BIN_B [BIN...] -- ONB_ARGS...
# Runs `BIN ONB_ARGS` for each binary in turn, ROUNDS times interleaved, and
# prints wall and CPU (user + sys) time per binary, median (min-max), and the
# per-round ratios of each binary to the first. For comparing two builds of
# onb on a shared machine, where only interleaved ratios mean anything:
#   tools/compare_runs.sh 3 /tmp/onb-old build/onb -- accuracy --samples 1e8 --method paper
# "{}" in ONB_ARGS becomes a per-binary index (for distinct --output files).
set -eu
rounds=$1
shift
bins=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do bins+=("$1"); shift; done
[ $# -gt 0 ] && shift
[ ${#bins[@]} -ge 1 ] || { echo "usage: $0 ROUNDS BIN... -- ARGS..." >&2; exit 2; }
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for r in $(seq "$rounds"); do
    for i in "${!bins[@]}"; do
        args=("${@//\{\}/$i}")
        /usr/bin/time -a -o "$log" -f "$i %e %U %S" "${bins[$i]}" "${args[@]}" >/dev/null
    done
done
/usr/bin/python3 - "$log" "${bins[@]}" <<'PY'
import statistics as st, sys
rows = [l.split() for l in open(sys.argv[1]) if len(l.split()) == 4]
bins = sys.argv[2:]
d = {i: [(float(w), float(u) + float(s)) for n, w, u, s in rows if int(n) == i] for i in range(len(bins))}
f = lambda xs: "%.3f (%.3f-%.3f)" % (st.median(xs), min(xs), max(xs))
for i, b in enumerate(bins):
    print("%-30s wall %s s   cpu %s s" % (b, f([x[0] for x in d[i]]), f([x[1] for x in d[i]])))
for i, b in enumerate(bins[1:], 1):
    print("ratio %s / %s: wall %s   cpu %s" % (b, bins[0], f([x[0] / y[0] for x, y in zip(d[i], d[0])]),
                                             f([x[1] / y[1] for x, y in zip(d[i], d[0])])))
PY
