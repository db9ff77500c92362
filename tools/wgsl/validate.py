#!/usr/bin/env python3
"""Compiles WGSL files with wgpu (naga) on the first Vulkan adapter, the way
wgpu_run.py does, and prints each file's errors. For the docs' snippets
(tests/docs_test.py wgsl), so that no naga-cli is needed.

Usage: validate.py FILE...   Exit 1 if any file fails, 2 without an adapter.
"""
import sys

import wgpu


def main(paths):
    adapters = [a for a in wgpu.gpu.enumerate_adapters_sync() if a.info["backend_type"] == "Vulkan"]
    if not adapters:
        sys.exit("validate.py: no Vulkan adapter")
    # shader-f16 where the adapter has it (lavapipe does), so that modules
    # starting with `enable f16;` compile as they would in a user's app.
    features = [f for f in ("shader-f16",) if f in adapters[0].features]
    device = adapters[0].request_device_sync(required_features=features)
    failed = 0
    for path in paths:
        with open(path) as f:
            code = f.read()
        try:
            module = device.create_shader_module(code=code)
            errors = [m.message for m in module.get_compilation_info_sync() if m.type == "error"]
        except Exception as e:  # wgpu raises on a module that does not parse
            errors = [str(e)]
        if errors:
            failed += 1
            print(f"{path}: " + "; ".join(errors)[:400])
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
