#!/usr/bin/env python3
"""Runs shaders/onb.wgsl and onb_tangent.wgsl in wgpu (wgpu-py, naga) on the
inputs that `onb_wgsl export DIR` wrote, and writes the results beside them
(tools/wgsl/onb_wgsl.cpp names the files).

Usage: wgpu_run.py DIR [--adapter SUBSTRING]
The adapter is the first Vulkan adapter whose name contains SUBSTRING
(default: llvmpipe, Mesa's lavapipe; SwiftShader: set VK_DRIVER_FILES to its
ICD and pass SwiftShader). Exit 2: no such adapter or a bad folder.
"""
import argparse
import json
import pathlib
import sys

import numpy as np
import wgpu

ROOT = pathlib.Path(__file__).resolve().parents[2]
SOURCES = [ROOT / "shaders/onb.wgsl", ROOT / "shaders/onb_tangent.wgsl", ROOT / "tools/wgsl/harness.wgsl"]
WORKGROUP = 64


def pick_adapter(substring):
    adapters = [a for a in wgpu.gpu.enumerate_adapters_sync() if a.info["backend_type"] == "Vulkan"]
    for a in adapters:
        if substring.lower() in a.info["device"].lower():
            return a
    names = ", ".join(a.info["device"] for a in adapters) or "none"
    sys.exit(f"wgpu_run.py: no Vulkan adapter named like '{substring}' (found: {names})")


class Runner:
    def __init__(self, device):
        self.device = device
        self.module = device.create_shader_module(code="".join(p.read_text() for p in SOURCES))
        info = self.module.get_compilation_info_sync()
        if any(m.type == "error" for m in info):
            sys.exit("wgpu_run.py: " + "; ".join(m.message for m in info))

    def run(self, entry, constants, words, count, out_per_item):
        """Dispatches `entry` over `count` items of `words` (u32), returns u32 out."""
        d = self.device
        pipeline = d.create_compute_pipeline(
            layout="auto", compute={"module": self.module, "entry_point": entry, "constants": constants})
        src = d.create_buffer_with_data(data=words, usage=wgpu.BufferUsage.STORAGE)
        out = d.create_buffer(size=4 * out_per_item * count, usage=wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_SRC)
        group = d.create_bind_group(layout=pipeline.get_bind_group_layout(0), entries=[
            {"binding": 0, "resource": {"buffer": src}}, {"binding": 1, "resource": {"buffer": out}}])
        groups = -(-count // WORKGROUP)
        x = min(groups, 65535)
        y = -(-groups // x)
        enc = d.create_command_encoder()
        cp = enc.begin_compute_pass()
        cp.set_pipeline(pipeline)
        cp.set_bind_group(0, group)
        cp.dispatch_workgroups(x, y)
        cp.end()
        d.queue.submit([enc.finish()])
        return np.frombuffer(d.queue.read_buffer(out), dtype="<u4")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", type=pathlib.Path)
    ap.add_argument("--adapter", default="llvmpipe")
    args = ap.parse_args()
    try:
        manifest = json.loads((args.dir / "manifest.json").read_text())
    except OSError as e:
        sys.exit(f"wgpu_run.py: {e}")
    adapter = pick_adapter(args.adapter)
    runner = Runner(adapter.request_device_sync())
    load = lambda name: np.fromfile(args.dir / name, dtype="<u4")
    normals, frames, words = load("normals.bin"), load("tangent_in.bin"), load("words_in.bin")
    for m in (row["id"] for row in manifest["methods"]):  # every method of onb::method_table
        out = runner.run("onb_harness_frames", {"ONB_HARNESS_METHOD": m}, normals, manifest["vectors"], 6)
        out.tofile(args.dir / f"frames_{m}.bin")
        out = runner.run("onb_harness_pack", {"ONB_TANGENT_REFERENCE": m}, frames, manifest["tangent_frames"], 3)
        out.tofile(args.dir / f"pack_{m}.bin")
        out = runner.run("onb_harness_unpack", {"ONB_TANGENT_REFERENCE": m}, words, manifest["words"], 14)
        out.tofile(args.dir / f"unpack_{m}.bin")
    i = adapter.info
    line = f"{i['device']} ({i['description']}), wgpu {wgpu.__version__}, backend {i['backend_type']}"
    (args.dir / "adapter.txt").write_text(line + "\n")
    print("wgpu_run.py:", line)


if __name__ == "__main__":
    main()
