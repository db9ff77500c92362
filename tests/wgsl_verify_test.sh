#!/usr/bin/env bash
# The WGSL check's verifier (tools/wgsl/onb_wgsl.cpp) against planted errors:
# the C++ reference's own results pass; a zero of the wrong sign, one wrong
# tangent word, one wrong unpacked component each fail, naming their row; a
# NaN with another payload passes (onb check's NaN rule); a denormal flushed
# to zero fails with --denormals preserve and passes with either; a missing
# result is a harness error (exit 2).
# Usage: wgsl_verify_test.sh <onb_wgsl> <python3>
set -euo pipefail
tool=$1 py=$2
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
lib_init wgsl_verify_test
dir=$work
# A failure stops the script: each later plan starts from the state the
# earlier ones left.
fail() { bad "$*" >&2; lib_summary; exit 1; }
"$tool" export "$dir" --count 4096 >/dev/null
"$tool" reference "$dir"
# One row per method and set, and four tangent rows (pack and unpack, 32 and 64 bits) per method.
rows=$("$py" -c 'import json, sys; m = json.load(open(sys.argv[1])); print(len(m["methods"]) * (len(m["sets"]) + 4))' \
    "$dir/manifest.json")
fresh() { "$tool" reference "$dir"; }
verify() { "$tool" verify "$dir" --implementation test "$@" >"$dir/out.txt" 2>&1; }
expect() { # expect <exit status> <text in the output> [verify options]
    local want=$1 text=$2 got=0
    shift 2
    verify "$@" || got=$?
    [ "$got" = "$want" ] || { cat "$dir/out.txt"; fail "verify $* exited $got, expected $want ($text)"; }
    grep -q -- "$text" "$dir/out.txt" || { cat "$dir/out.txt"; fail "no '$text' in the output"; }
    ok
}
# set_word FILE INDEX-EXPR: rewrites one u32 word of FILE chosen by a numpy
# expression over the words `w` (and the normals `n`, as u32), new value `v`.
set_word() {
    "$py" - "$dir" "$1" "$2" "$3" <<'PY'
import sys, numpy as np
d, name, where, value = sys.argv[1:]
w = np.fromfile(f"{d}/{name}", dtype="<u4")
n = np.fromfile(f"{d}/normals.bin", dtype="<u4")
i = int(eval(where))
w[i] = eval(value, {"w": w, "i": i, "np": np})
w.tofile(f"{d}/{name}")
PY
}
expect 0 "all $rows wgsl rows agree" --denormals preserve
# +0 where the reference has -0: b1.y of branchless at the first axis (+x with
# +0, +0: b1 = (-0, 1, -0)... whatever it is, its sign bit flips).
set_word frames_0.bin "np.flatnonzero((w & 0x7fffffff) == 0)[0]" "w[i] ^ 0x80000000"
expect 1 "branchless .* beyond bound" --denormals preserve
fresh
# One tangent word off by one angle code, for an exact reference method.
set_word pack_6.bin "0" "w[i] ^ (1 << 20)"
expect 1 "continuous .*tangent pack32 .* beyond bound"
fresh
set_word unpack_0.bin "7" "w[i] ^ 1"
expect 1 "branchless .*tangent unpack64 .* beyond bound"
fresh
# A NaN with another payload and sign agrees with NaN.
set_word frames_3.bin "np.flatnonzero(((w & 0x7f800000) == 0x7f800000) & ((w & 0x7fffff) != 0))[0]" "0xffc00001"
expect 0 "all $rows wgsl rows agree" --denormals preserve
fresh
# A denormal result flushed to a zero of its sign: wrong for a device that
# preserves, allowed under WGSL's rules.
set_word frames_6.bin "np.flatnonzero(((w & 0x7f800000) == 0) & ((w & 0x7fffff) != 0))[0]" "w[i] & 0x80000000"
expect 1 "continuous .*denormal component .* beyond bound" --denormals preserve
expect 0 "continuous .*denormal component .* exact, 1 flushed" --denormals either
rm "$dir/pack_2.bin"
expect 2 "pack_2.bin: cannot open"
lib_summary
