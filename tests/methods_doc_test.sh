#!/usr/bin/env bash
# The methods' record reaches the docs and the charts as `onb methods` prints
# it: docs/api.md holds `onb methods --markdown` between its markers, and
# docs/results/methods.json (what the committed charts were drawn from) is
# `onb methods --json`. A row added to onb::method_table and not regenerated
# fails here, naming the command that mends it.
#   methods_doc_test.sh ONB ROOT
set -euo pipefail
onb=$1 root=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

"$onb" methods --markdown >"$tmp/table.md"
/usr/bin/python3 - "$root/docs/api.md" "$tmp/table.md" <<'PY' || fail=1
import sys
doc, want = open(sys.argv[1]).read(), open(sys.argv[2]).read()
start, end = "<!-- onb methods --markdown -->\n", "<!-- end onb methods -->"
if start not in doc or end not in doc:
    sys.exit(f"{sys.argv[1]}: no '{start.strip()}' ... '{end}' block")
got = doc.split(start, 1)[1].split(end, 1)[0]
if got != want:
    sys.exit(f"{sys.argv[1]}: the methods table differs from `onb methods --markdown`; paste its output "
             "between the markers")
PY

"$onb" methods --json "$tmp/methods.json" >/dev/null
if ! cmp -s "$tmp/methods.json" "$root/docs/results/methods.json"; then
    echo "docs/results/methods.json differs from \`onb methods --json\` (run: onb methods --json docs/results/methods.json)" >&2
    fail=1
fi
[ "$fail" = 0 ] && echo "methods_doc: docs/api.md's table and docs/results/methods.json are onb::method_table's"
exit "$fail"
