#!/bin/bash
# onb frames with .npy files, read and written by numpy: the frames equal the
# text path's bit for bit, the row count is right with text input too, and
# bad files are exit 2, one line naming the file, no output.
# Usage: npy_test.sh ONB PYTHON3 (Debian's, with python3-numpy)
set -u
onb=$1
py=$2
# shellcheck source=lib.sh
. "$(dirname "$0")/lib.sh"
lib_init npy

"$py" - <<'PY' || bad "numpy could not write the inputs"
import numpy as np
rng = np.random.default_rng(1)
v = rng.normal(size=(70001, 3))
v /= np.linalg.norm(v, axis=1, keepdims=True)
v = v.astype(np.float32)
v[:4] = [[0, 0, 1], [0, 0, -1], [0, -0.0, -1], [3, 4, 5]]
np.save("in.npy", v)
with open("in.txt", "w") as f:
    f.write("".join("%.9g %.9g %.9g\n" % tuple(float(x) for x in r) for r in v))
np.save("f8.npy", v.astype(np.float64))
np.save("shape.npy", v[:, :2].copy())
np.save("fortran.npy", np.asfortranarray(v[:3]))
assert b"'fortran_order': True" in open("fortran.npy", "rb").read(128)
# The same vectors under the version 2.0 and 3.0 headers (4-byte header
# length; 3.0 allows a UTF-8 header).
for version in (2, 3):
    with open("in_v%d.npy" % version, "wb") as f:
        np.lib.format.write_array(f, v, version=(version, 0))
    assert open("in_v%d.npy" % version, "rb").read(8) == b"\x93NUMPY" + bytes([version, 0])
np.save("big_endian.npy", v.astype(">f4"))
np.save("empty.npy", np.zeros((0, 3), np.float32))
raw = open("in.npy", "rb").read()
open("truncated.npy", "wb").write(raw[:-5])
open("nan_header.npy", "wb").write(raw.replace(b"(70001, 3)", b"(nan, 3)  "))
PY

for m in branchless continuous; do
    "$onb" frames --method $m --input in.npy --output out-$m.npy || bad "$m: npy to npy failed"
    "$onb" frames --method $m --input in.txt --output out-$m.txt || bad "$m: text to text failed"
    "$onb" frames --method $m --input in.txt --output out-txt-$m.npy || bad "$m: text to npy failed"
    "$onb" frames --method $m --format npy --input in.npy --output out-forced-$m.bin || bad "$m: --format npy failed"
    for version in 2 3; do
        "$onb" frames --method $m --input in_v$version.npy --output out-v$version-$m.npy || bad "$m: a $version.0 header failed"
    done
    "$py" - "$m" <<'PY' || bad "$m: numpy's reading of the output"
import sys
import numpy as np
m = sys.argv[1]
a = np.load("out-%s.npy" % m)
assert a.shape == (70001, 2, 3) and a.dtype == np.float32, (a.shape, a.dtype)
t = np.loadtxt("out-%s.txt" % m, dtype=np.float32).reshape(-1, 2, 3)
assert np.array_equal(a.view(np.uint32), t.view(np.uint32)), "npy and text frames differ"
b = np.load("out-txt-%s.npy" % m)
assert np.array_equal(a.view(np.uint32), b.view(np.uint32)), "text-input npy differs"
c = np.fromfile("out-forced-%s.bin" % m, dtype=np.uint8)
assert c.tobytes() == open("out-%s.npy" % m, "rb").read(), "--format npy differs"
for version in (2, 3):
    d = np.load("out-v%d-%s.npy" % (version, m))
    assert np.array_equal(a.view(np.uint32), d.view(np.uint32)), "frames of the %d.0 header differ" % version
# The frames are frames: b1, b2, n orthonormal to float precision.
n = np.load("in.npy").astype(np.float64)[4:]  # the unit rows
b1, b2 = a[4:, 0].astype(np.float64), a[4:, 1].astype(np.float64)
for x, y in ((b1, b2), (b1, n), (b2, n)):
    assert np.abs((x * y).sum(axis=1)).max() < 1e-6
assert np.abs(np.linalg.norm(b1, axis=1) - 1).max() < 1e-6
# In this order: b1 x b2 = n (right-handed), so b1 and b2 swapped fail.
assert np.abs(np.cross(b1, b2) - n).max() < 1e-6, "b1 x b2 is not n"
PY
done

# bad_file <name> <file> <message fragment>: frames refuses the file with one
# line naming it, then the fragment.
bad_file() {
    expect_error "$1" 2 "$3" --absent out.npy -- frames --input "$2" --output out.npy
    case "$(cat stderr.txt)" in *"$2"*"$3"*) ;; *) bad "$1: message '$(cat stderr.txt)' lacks '$2' ... '$3'" ;; esac
    if ls out.npy.* >/dev/null 2>&1; then bad "$1: left output"; fi
    rm -f out.npy out.npy.*
}
bad_file "float64" f8.npy "dtype '<f8', expected '<f4'"
bad_file "shape" shape.npy "shape (70001, 2), expected (N, 3)"
bad_file "big-endian" big_endian.npy "dtype '>f4'"
bad_file "fortran order" fortran.npy "fortran_order True"
bad_file "empty" empty.npy "no vectors"
bad_file "truncated" truncated.npy "truncated"
bad_file "nan in header" nan_header.npy "not a whole number"

cp in.txt text.npy
bad_file "text named .npy" text.npy "not a .npy file"

lib_summary
