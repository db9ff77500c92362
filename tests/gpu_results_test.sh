#!/bin/bash
# tools/gpu-results.sh --quick --device lavapipe (or DEVICE): every file it
# promises, the accuracy run with every method of `onb methods`, the bench JSON naming
# the device, the charts drawn, and a bad argument refused with exit 2.
# (--device lavapipe was refused before issue 26: lavapipe calls itself
# llvmpipe.)
# Usage: gpu_results_test.sh SOURCE_DIR ONB PYTHON3 [DEVICE]
set -u
src=$1 onb=$2 py=$3 device=${4:-lavapipe}
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init "gpu-results --quick"
out=$work
"$src/tools/gpu-results.sh" --quick --device "$device" --onb "$onb" --out "$out/r" 2>"$out/log"
rc=$?
[ $rc -eq 0 ] && ok || { cat "$out/log"; bad "exit $rc"; }
for f in devices.txt check.txt accuracy-double.txt accuracy-double.json bench.json commands.txt \
         charts/speed_accuracy.png charts/speed_table.md; do
    [ -s "$out/r/$f" ] && ok || bad "missing or empty: $f"
done
"$onb" methods --json "$out/methods.json" >/dev/null
"$py" - "$out/r" "$device" "$out/methods.json" <<'PY' && ok || bad "JSON contents"
import json, sys
d = sys.argv[1]
want = {"lavapipe": "llvmpipe", "swiftshader": "SwiftShader"}.get(sys.argv[2], sys.argv[2])
a = json.load(open(d + "/accuracy-double.json"))
k = len(json.load(open(sys.argv[3]))["methods"])
assert len(a["methods"]) == k and a["samples"] == 1000000, (len(a["methods"]), k, a["samples"])
b = json.load(open(d + "/bench.json"))
assert b["device"] == a["device"], (b["device"], a["device"])
assert want.lower() in a["device"].lower(), (want, a["device"])
PY
grep -q "accuracy --samples 1e6 --method all" "$out/r/commands.txt" && ok || bad "commands.txt lacks the accuracy run"
"$src/tools/gpu-results.sh" --bogus >/dev/null 2>&1
[ $? -eq 2 ] && ok || bad "--bogus not refused with exit 2"
lib_summary
