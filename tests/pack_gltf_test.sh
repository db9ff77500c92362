#!/usr/bin/env bash
# `onb pack` and `onb unpack` on glTF 2.0 assets (tests/make_gltf.py makes
# them: an interleaved buffer view shared by two primitives, tightly packed
# accessors, an external .bin, an image file, a .glb), as an asset pipeline
# runs them: the words go in as _TANGENT_FRAME (UNSIGNED_INT SCALAR, VEC2 for
# 64 bits) with the record in the accessor's extras, the same words as onb
# pack writes to a file; NORMAL and TANGENT stay unless --drop-float; the
# image keeps its URI; onb unpack reads the asset back and refuses a
# contradicting --reference. A primitive without TANGENT, morph targets under
# --drop-float and a file that is no glTF are refused (exit 2, one line).
# Usage: pack_gltf_test.sh <path to onb>
set -u
onb=$(realpath "$1")
here=$(realpath "$(dirname "${BASH_SOURCE[0]}")")
source "$here/lib.sh"
lib_init pack_gltf_test
py=/usr/bin/python3 # Debian's, with numpy (bootstrap.sh installs python3-numpy)
"$py" "$here/make_gltf.py" . || { bad "make_gltf.py failed"; lib_summary; exit; }

# The words and the frames, as the glTF and as plain files, for both layouts.
for layout in 32 64; do
    "$onb" pack --layout $layout --input mesh.gltf --output w$layout.txt >table.txt 2>stderr.txt &&
        "$onb" pack --layout $layout --input mesh.gltf --output y$layout.gltf >/dev/null 2>>stderr.txt &&
        "$onb" pack --layout $layout --input mesh.glb --output y$layout.glb --drop-float >/dev/null 2>>stderr.txt &&
        ok || bad "pack $layout: $(cat stderr.txt)"
    "$onb" unpack --input w$layout.txt --output f$layout.txt 2>stderr.txt &&
        "$onb" unpack --input y$layout.gltf --output g$layout.txt 2>>stderr.txt &&
        "$onb" unpack --input y$layout.glb --output b$layout.txt 2>>stderr.txt && ok ||
        bad "unpack $layout (no --layout: the record gives it): $(cat stderr.txt)"
    # Same machine, same binary: the frames are the same bytes.
    cmp -s f$layout.txt g$layout.txt && cmp -s f$layout.txt b$layout.txt && ok ||
        bad "layout $layout: the .gltf, the .glb and the word file unpack differently"
    "$py" - $layout w$layout.txt y$layout.gltf y$layout.glb f$layout.txt <<'PY' && ok || bad "layout $layout: the assets (above)"
import base64, json, struct, sys
import numpy as np
bits, words_txt, gltf_path, glb_path, frames_txt = int(sys.argv[1]), *sys.argv[2:]
want = [int(l, 16) for l in open(words_txt) if not l.startswith("#")]
def buffer(j, blob):
    b = j["buffers"][0]
    return blob if "uri" not in b else base64.b64decode(b["uri"].split(",", 1)[1])
def words(j, blob, prim):
    a = j["accessors"][prim["attributes"]["_TANGENT_FRAME"]]
    assert a["componentType"] == 5125 and a["type"] == ("VEC2" if bits == 64 else "SCALAR"), a
    assert a["extras"]["onb"] == f"onb-tangent-1 layout={bits} reference=continuous", a["extras"]
    v = j["bufferViews"][a["bufferView"]]
    u = np.frombuffer(buffer(j, blob), "<u4", count=a["count"] * bits // 32, offset=v.get("byteOffset", 0))
    return [int(x) for x in u] if bits == 32 else [int(lo) | int(hi) << 32 for lo, hi in u.reshape(-1, 2)]
g = json.load(open(gltf_path))
raw = open(glb_path, "rb").read()
n = struct.unpack("<I", raw[12:16])[0]
b = json.loads(raw[20:20 + n])
for asset, blob, dropped in ((g, None, False), (b, raw[28 + n:], True)):
    prims = [p for m in asset["meshes"] for p in m["primitives"]]
    shared, own = words(asset, blob, prims[0]), words(asset, blob, prims[2])
    assert prims[0]["attributes"]["_TANGENT_FRAME"] == prims[1]["attributes"]["_TANGENT_FRAME"], "shared accessors"
    assert shared + own == want, (shared + own, want)
    for p in prims:
        assert ("NORMAL" in p["attributes"]) != dropped and ("TANGENT" in p["attributes"]) != dropped, p
        assert "POSITION" in p["attributes"], p
    assert asset["images"] == [{"uri": "albedo.png"}], asset["images"]
# The frames came back near the input: normals within a degree (the stand-in aside).
src = json.load(open("mesh.gltf"))
blob = open("mesh.bin", "rb").read()
inter = np.frombuffer(blob, "<f4", count=50).reshape(5, 10)
back = np.loadtxt(frames_txt)
cos = (back[:5, :3] * inter[:, 3:6]).sum(1)
assert (cos > np.cos(np.radians(1))).all() and (back[:5, 6] == inter[:, 9]).all(), (cos, back[:5, 6])
PY
done
grep -q "^rotation " table.txt && grep -q "^9 frames, 1 given a stand-in" table.txt && ok || bad "pack's table: $(cat table.txt)"
"$onb" pack --input mesh.gltf --output x.txt 2>stderr.txt >/dev/null
grep -q "mesh.gltf: 1 frames got a stand-in .* the first is mesh 1 'own' primitive 0 vertex 3" stderr.txt && ok ||
    bad "the stand-in line names no vertex: $(cat stderr.txt)"

# Refusals: one line, exit 2, no output.
expect_error "reference against the asset's record" 2 "--reference branchless: y32.gltf records reference=continuous" \
    --absent out.txt -- unpack --reference branchless --input y32.gltf --output out.txt
expect_error "layout against the asset's record" 2 "--layout 32: y64.glb records layout=64" --absent out.txt -- \
    unpack --layout 32 --input y64.glb --output out.txt
expect_error "no TANGENT" 2 "no_tangent.gltf: mesh 1 'own' primitive 0 has NORMAL but no TANGENT" --absent out.gltf -- \
    pack --input no_tangent.gltf --output out.gltf
expect_error "morph targets with --drop-float" 2 "--drop-float: morph.gltf: mesh 0 'shared' primitive 0 has morph targets" \
    --absent out.gltf -- pack --input morph.gltf --output out.gltf --drop-float
"$onb" pack --input morph.gltf --output out.gltf >/dev/null 2>stderr.txt &&
    grep -q "morph.gltf: mesh 0 'shared' primitive 0 has morph targets .* base mesh only" stderr.txt && ok ||
    bad "morph targets without --drop-float: no warning: $(cat stderr.txt)"
echo '{"asset": ' >junk.gltf
expect_error "not glTF" 2 "junk.gltf: not a glTF asset onb can read" --absent out.gltf -- pack --input junk.gltf --output out.gltf
expect_error "unpacked mesh" 2 "mesh.gltf: mesh 0 'shared' primitive 0 has no _TANGENT_FRAME" --absent out.txt -- \
    unpack --input mesh.gltf --output out.txt
expect_error "glTF out of words" 2 "--output out.gltf: words go into a glTF asset only from a glTF --input" \
    --absent out.gltf -- pack --input w32.txt --output out.gltf
expect_error "--drop-float to words" 2 "--drop-float: only with a glTF --output" --absent out.txt -- \
    pack --input mesh.gltf --output out.txt --drop-float

lib_summary
