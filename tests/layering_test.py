#!/usr/bin/env python3
"""The source tree's layering (README "Source layout"): every quoted include
in src/ names a layer folder, and no layer includes one above it. Shaders:
the public includes in shaders/ include nothing of shaders/kernels/.

Usage: layering_test.py <repository root>. Exit 1 names each offending line.
"""
import pathlib
import re
import sys

# Each layer and the layers it may include (itself always).
ALLOWED = {
    "onb": set(),
    "vectors": {"onb"},
    "io": {"onb", "vectors"},
    "gpu": {"onb", "vectors"},
    "study": {"onb", "vectors", "io", "gpu"},
    "cli": {"onb", "vectors", "io", "gpu", "study"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def check_sources(src: pathlib.Path) -> list[str]:
    errors = []
    for path in sorted(src.rglob("*")):
        if path.suffix not in {".hpp", ".cpp"}:
            continue
        layer = path.relative_to(src).parts[0]
        if layer not in ALLOWED:
            errors.append(f"{path}: not in a layer folder ({', '.join(ALLOWED)})")
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            target = m.group(1).split("/")[0]
            if "/" not in m.group(1) or target not in ALLOWED:
                errors.append(f"{path}:{number}: #include \"{m.group(1)}\" does not name a layer")
            elif target != layer and target not in ALLOWED[layer]:
                errors.append(f"{path}:{number}: {layer}/ includes {target}/, which is above it")
    return errors


def check_shaders(shaders: pathlib.Path) -> list[str]:
    errors = []
    kernels = {p.name for p in (shaders / "kernels").glob("*")}
    for path in sorted(shaders.glob("*.*")):
        for number, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if m and (m.group(1).startswith("kernels/") or m.group(1) in kernels):
                errors.append(f"{path}:{number}: a public include includes the kernel file {m.group(1)}")
    return errors


def main() -> int:
    root = pathlib.Path(sys.argv[1])
    errors = check_sources(root / "src") + check_shaders(root / "shaders")
    for e in errors:
        print(e)
    print(f"layering: {len(errors)} violations")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
