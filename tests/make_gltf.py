#!/usr/bin/python3
"""Writes the small glTF 2.0 assets that pack_gltf_test.sh packs, made the way
exporters make them, so that every path of onb's reader is taken:

  mesh.gltf       mesh 0: two primitives sharing one interleaved vertex
                  buffer view (POSITION, NORMAL, TANGENT; byteStride 40), so
                  one accessor pair; mesh 1: its own tightly packed accessors,
                  one of its tangents parallel to its normal (a stand-in).
                  The buffer is an external .bin; an image refers to a file.
  mesh.glb        the same asset as one binary file.
  no_tangent.gltf mesh 1 without TANGENT.
  morph.gltf      mesh 0 with a morph target that moves NORMAL.

Usage: make_gltf.py OUT_DIR
"""
import base64
import json
import struct
import sys
from pathlib import Path

import numpy as np


def frames():
    """Mesh 0: 5 vertices of random unit normals with tangents made
    orthogonal to them; mesh 1: 4 vertices, the last tangent parallel."""
    rng = np.random.default_rng(7)
    n = rng.normal(size=(5, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    t = rng.normal(size=(5, 3))
    t -= (t * n).sum(1, keepdims=True) * n
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    w = np.array([1, -1, 1, 1, -1.0])
    n1 = np.array([[0, 0, 1], [0, 1, 0], [0.6, 0.8, 0], [0, 0, -1.0]])
    t1 = np.array([[1, 0, 0], [0, 0, 1], [0, 0, -1], [0, 0, 1.0]])
    w1 = np.array([1, -1, 1, 1.0])
    return (n, t, w), (n1, t1, w1)


def asset(tangent_on_mesh1=True, morph=False):
    (n, t, w), (n1, t1, w1) = frames()
    pos = np.arange(15, dtype=np.float32).reshape(5, 3)
    inter = np.concatenate([pos, n, t, w[:, None]], axis=1).astype(np.float32)  # 10 floats, 40 bytes
    blob = inter.tobytes()
    views, accessors = [{"buffer": 0, "byteOffset": 0, "byteLength": len(blob), "byteStride": 40}], []

    def accessor(view, offset, count, kind):
        accessors.append({"bufferView": view, "byteOffset": offset, "componentType": 5126,
                          "count": count, "type": kind})
        return len(accessors) - 1

    p0 = {"POSITION": accessor(0, 0, 5, "VEC3"), "NORMAL": accessor(0, 12, 5, "VEC3"),
          "TANGENT": accessor(0, 24, 5, "VEC4")}
    p1 = {}
    for name, data in (("NORMAL", n1), ("TANGENT", np.concatenate([t1, w1[:, None]], 1)), ("POSITION", n1)):
        if name == "TANGENT" and not tangent_on_mesh1:
            continue
        raw = data.astype(np.float32).tobytes()
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(raw)})
        blob += raw
        p1[name] = accessor(len(views) - 1, 0, 4, "VEC3" if name != "TANGENT" else "VEC4")
    prim0 = {"attributes": p0, "mode": 0}
    if morph:
        prim0["targets"] = [{"NORMAL": p0["NORMAL"]}]
    gltf = {
        "asset": {"version": "2.0", "generator": "onb tests/make_gltf.py"},
        "scenes": [{"nodes": [0, 1]}], "scene": 0,
        "nodes": [{"mesh": 0}, {"mesh": 1}],
        "meshes": [{"name": "shared", "primitives": [prim0, {"attributes": dict(p0), "mode": 1}]},
                   {"name": "own", "primitives": [{"attributes": p1}]}],
        "buffers": [{"byteLength": len(blob)}], "bufferViews": views, "accessors": accessors,
        "images": [{"uri": "albedo.png"}],
    }
    return gltf, blob


def write_gltf(path, gltf, blob):
    gltf["buffers"][0]["uri"] = path.stem + ".bin"
    (path.parent / (path.stem + ".bin")).write_bytes(blob)
    path.write_text(json.dumps(gltf, indent=1))


def write_glb(path, gltf, blob):
    text = json.dumps(gltf).encode()
    text += b" " * (-len(text) % 4)
    blob += b"\0" * (-len(blob) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    path.write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


def main():
    out = Path(sys.argv[1])
    # A 1x1 PNG for the image the assets refer to (not decoded by onb).
    (out / "albedo.png").write_bytes(base64.b64decode(
        "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8DwHwAFBQIAX8jx0gAAAABJRU5ErkJggg=="))
    write_gltf(out / "mesh.gltf", *asset())
    write_glb(out / "mesh.glb", *asset())
    write_gltf(out / "no_tangent.gltf", *asset(tangent_on_mesh1=False))
    write_gltf(out / "morph.gltf", *asset(morph=True))


if __name__ == "__main__":
    main()
