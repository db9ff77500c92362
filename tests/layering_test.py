#!/usr/bin/env python3
"""The source tree's shape (CONTRIBUTING.md "Source layout").

Layering: every quoted include in src/ names a layer folder, and no layer
includes one above it; the public includes in shaders/ include nothing of
shaders/kernels/. With --function-lines N instead: no function body in src/
is longer than N lines (a body runs from a '{' alone at column 0 to the next
'}' at column 0, which is how this tree formats function definitions).

Usage: layering_test.py <repository root> [--function-lines N].
Exit 1 names each offending line.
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


def check_function_lengths(src: pathlib.Path, limit: int) -> list[str]:
    errors = []
    for path in sorted(src.rglob("*.[ch]pp")):
        start = None
        for number, line in enumerate(path.read_text().splitlines(), 1):
            if line.startswith("{"):
                start = number
            elif line.startswith("}") and start is not None:
                if number - start - 1 > limit:
                    errors.append(f"{path}:{start}: a function body of {number - start - 1} lines (limit {limit})")
                start = None
    return errors


def main() -> int:
    root = pathlib.Path(sys.argv[1])
    if len(sys.argv) == 4 and sys.argv[2] == "--function-lines":
        errors, what = check_function_lengths(root / "src", int(sys.argv[3])), "function length"
    else:
        errors, what = check_sources(root / "src") + check_shaders(root / "shaders"), "layering"
    for e in errors:
        print(e)
    print(f"{what}: {len(errors)} violations")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
