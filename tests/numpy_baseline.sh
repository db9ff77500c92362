#!/usr/bin/env bash
# Runs a command with numpy held to its baseline SIMD paths: every feature
# numpy dispatches to at run time and this CPU has goes into
# NPY_DISABLE_CPU_FEATURES, so the command draws and computes as numpy does
# on the oldest x86-64 CPU it supports. Checks that numpy obeyed (it warns and
# goes on for a name it does not know). Usage: numpy_baseline.sh PYTHON3 COMMAND...
set -euo pipefail
python=$1
shift
# The dispatched features numpy uses here, as it starts under this environment.
in_use() {
    "$python" -W ignore -c '
from numpy.core._multiarray_umath import __cpu_dispatch__, __cpu_features__
print(" ".join(f for f in __cpu_dispatch__ if __cpu_features__.get(f)))'
}
features=$(in_use)
export NPY_DISABLE_CPU_FEATURES=$features
left=$(in_use)
if [ -n "$left" ]; then
    echo "numpy_baseline: numpy still uses $left" >&2
    exit 1
fi
echo "numpy_baseline: numpy's ${features:-no} dispatched features disabled"
exec "$@"
