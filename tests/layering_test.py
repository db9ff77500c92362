#!/usr/bin/env python3
"""The source tree's shape (CONTRIBUTING.md "Source layout").

Layering: every include of the project's own headers in src/ is quoted and
names a layer folder, and no layer includes one above it; an angle-bracket
include that names a layer (<study/check.hpp>) is refused as well. Third-party
headers are allowed per layer (THIRD_PARTY below: Vulkan only in gpu/, libpng and tinygltf
only in io/, nlohmann-json in study/ and cli/, CLI11 in cli/; GLM everywhere,
because it is the vocabulary of onb/'s API, whose vec3 every layer passes
around). The public includes in shaders/ include nothing of shaders/kernels/.

With --function-lines N instead: no function body in src/ is longer than N
lines, counted between its braces. Bodies are found by brace depth over the
code with comments and literals removed, so member functions defined inside
a class (and lambdas at namespace scope) are measured too.

Before the real tree, each mode runs itself on planted trees (a member
function of N + 1 lines, an upward angle include, Vulkan outside gpu/) and
fails if it misses one, or if it read no file.

Usage: layering_test.py <repository root> [--function-lines N].
Exit 1 names each offending line.
"""
import pathlib
import re
import sys
import tempfile

# Each layer and the layers it may include (itself always).
ALLOWED = {
    "onb": set(),
    "vectors": {"onb"},
    "io": {"onb", "vectors"},
    "gpu": {"onb", "vectors"},
    "study": {"onb", "vectors", "io", "gpu"},
    "cli": {"onb", "vectors", "io", "gpu", "study"},
}
# Third-party headers by the first part of their path, and the layers that
# may include them.
EVERY_LAYER = set(ALLOWED)
THIRD_PARTY = {
    "glm": EVERY_LAYER,
    "vulkan": {"gpu"},
    "png.h": {"io"},
    "tiny_gltf.h": {"io"},
    "nlohmann": {"study", "cli"},
    "CLI": {"cli"},
    # The x86 MXCSR intrinsics: the bad-input study's flush-to-zero reference.
    "xmmintrin.h": {"study"},
    "pmmintrin.h": {"study"},
}
# POSIX headers any layer may use.
SYSTEM = {"unistd.h", "spawn.h", "signal.h", "fcntl.h", "dlfcn.h", "sys"}
QUOTED = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
ANGLE = re.compile(r"^\s*#\s*include\s+<([^>]+)>")


def check_include(path, number, layer, name, quoted):
    first = name.split("/")[0]
    if quoted or first in ALLOWED:
        if "/" not in name or first not in ALLOWED:
            return [f"{path}:{number}: #include \"{name}\" does not name a layer"]
        if not quoted:
            return [f"{path}:{number}: #include <{name}>: the project's own headers are included with quotes"]
        if first != layer and first not in ALLOWED[layer]:
            return [f"{path}:{number}: {layer}/ includes {first}/, which is above it"]
        return []
    if "/" not in name and "." not in name:  # the C++ standard library
        return []
    if first in SYSTEM:
        return []
    if first not in THIRD_PARTY:
        return [f"{path}:{number}: #include <{name}>: an unknown third-party header (add it to THIRD_PARTY)"]
    if layer not in THIRD_PARTY[first]:
        return [f"{path}:{number}: #include <{name}> in {layer}/: allowed only in {', '.join(sorted(THIRD_PARTY[first]))}"]
    return []


def check_sources(src: pathlib.Path):
    errors, files = [], 0
    for path in sorted(src.rglob("*")):
        if path.suffix not in {".hpp", ".cpp"}:
            continue
        files += 1
        layer = path.relative_to(src).parts[0]
        if layer not in ALLOWED:
            errors.append(f"{path}: not in a layer folder ({', '.join(ALLOWED)})")
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            m, a = QUOTED.match(line), ANGLE.match(line)
            if m or a:
                errors += check_include(path, number, layer, (m or a).group(1), bool(m))
    return errors, files


def check_shaders(shaders: pathlib.Path):
    errors = []
    kernels = {p.name for p in (shaders / "kernels").glob("*")}
    for path in sorted(shaders.glob("*.*")):
        for number, line in enumerate(path.read_text().splitlines(), 1):
            m = QUOTED.match(line)
            if m and (m.group(1).startswith("kernels/") or m.group(1) in kernels):
                errors.append(f"{path}:{number}: a public include includes the kernel file {m.group(1)}")
    return errors


def strip_code(text: str) -> str:
    """The text with comments, string and character literals and preprocessor
    lines blanked (newlines kept, so line numbers hold)."""
    out, i, n = [], 0, len(text)
    blank = lambda s: re.sub(r"[^\n]", " ", s)
    while i < n:
        c = text[i]
        if text.startswith("//", i) or (c == "#" and (i == 0 or text[i - 1] == "\n")):
            j = text.find("\n", i)
            j = n if j < 0 else j
            while c == "#" and j > 0 and text[j - 1] == "\\" and j < n:  # continued directive
                j = text.find("\n", j + 1)
                j = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            delim = text[i + 2:text.find("(", i)]
            j = text.find(")" + delim + '"', i)
            j = n if j < 0 else j + len(delim) + 2
        elif c in "\"'" and not (c == "'" and i > 0 and text[i - 1].isalnum()):  # 1'000 digit separators
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j += 1
        else:
            out.append(c)
            i += 1
            continue
        out.append(blank(text[i:j]))
        i = j
    return "".join(out)


SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b|\bextern\s*$")
QUALIFIED = re.compile(r"(\)|\bconst|\bnoexcept|\boverride|\bfinal|\bmutable|\btry|\)\s*->\s*[^;{}()]*)\s*$")


def function_bodies(code: str):
    """(first line, lines between the braces) of every outermost function body."""
    bodies, i, head_start = [], 0, 0
    scopes = 0  # namespace/class braces open around i
    while i < len(code):
        c = code[i]
        if c in ";":
            head_start = i + 1
        elif c == "}":
            scopes -= 1
            head_start = i + 1
        elif c == "{":
            head = code[head_start:i]
            if SCOPE.search(head) and "(" not in head:
                scopes += 1
                head_start = i + 1
            else:
                # A body, or a brace initialiser (skipped whole, so its head
                # goes on: a constructor's `b_{a} {`).
                end = matching_brace(code, i)
                if QUALIFIED.search(head) or (head.rstrip().endswith("}") and ")" in head):
                    bodies.append((code.count("\n", 0, i) + 1, code.count("\n", i, end) - 1))
                    head_start = end + 1
                i = end + 1
                continue
        i += 1
    return bodies


def matching_brace(code: str, i: int) -> int:
    depth = 0
    for j in range(i, len(code)):
        if code[j] == "{":
            depth += 1
        elif code[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(code) - 1


FILE_LIMIT = 500  # lines of one source file in src/ (issue 24)


def check_function_lengths(src: pathlib.Path, limit: int):
    errors, files, bodies = [], 0, 0
    for path in sorted(src.rglob("*.[ch]pp")):
        files += 1
        total = len(path.read_text().splitlines())
        if total > FILE_LIMIT:
            errors.append(f"{path}: a file of {total} lines (limit {FILE_LIMIT})")
        for first, lines in function_bodies(strip_code(path.read_text())):
            bodies += 1
            if lines > limit:
                errors.append(f"{path}:{first}: a function body of {lines} lines (limit {limit})")
    return errors, files, bodies


def body(lines: int) -> str:
    return "".join(f"        x += {k};\n" for k in range(lines))


def self_test(limit: int) -> list[str]:
    """Plants that each mode must find; what it missed."""
    missed = []
    with tempfile.TemporaryDirectory() as tmp:
        src = pathlib.Path(tmp) / "src"
        (src / "gpu").mkdir(parents=True)
        (src / "io").mkdir()
        (src / "gpu" / "planted.hpp").write_text(
            "// { a brace in a comment\nnamespace onb {\nclass Planted {\npublic:\n"
            f"    int too_long() const\n    {{\n        int x = 0; const char* s = \"}}\";\n{body(limit - 1)}"
            "        return x;\n    }\n"
            f"    int just_fits()\n    {{\n{body(limit)}    }}\n"
            "    int inline_one() { return 1; }\n};\n"
            f"inline auto lambda = [](int x) {{\n{body(limit + 1)}    return x;\n}};\n}} // namespace onb\n"
            "#include <study/check.hpp>\n#include <png.h>\n#include <glm/vec3.hpp>\n#include \"onb/onb.hpp\"\n")
        (src / "io" / "fine.cpp").write_text(
            "#include <png.h>\n#include <vulkan/vulkan.h>\n#include <vector>\n#include \"gpu/device.hpp\"\n"
            "Foo::Foo(int a) : a_(a), b_{a} {\n    int c{2};\n}\n")
        (src / "io" / "long.cpp").write_text("// filler\n" * (FILE_LIMIT + 1))
        lines = (src / "gpu" / "planted.hpp").read_text().splitlines()
        at = lambda text, after=0: f"planted.hpp:{next(k for k in range(after, len(lines)) if text in lines[k]) + 1}:"
        errors, files, bodies = check_function_lengths(src, limit)
        found = " ".join(errors)
        if files != 3 or bodies != 5:
            missed.append(f"function bodies: {files} files and {bodies} bodies read, planted 3 and 5")
        if f"long.cpp: a file of {FILE_LIMIT + 1} lines" not in found:
            missed.append(f"the file of {FILE_LIMIT + 1} lines")
        member = at("{", lines.index("    int too_long() const"))
        if f"{member} a function body of {limit + 1} lines" not in found:
            missed.append(f"the member function of {limit + 1} lines ({member})")
        if f"{at('lambda')} a function body of {limit + 2} lines" not in found:
            missed.append(f"the lambda of {limit + 2} lines")
        if len(errors) != 3:
            missed.append(f"exactly the 2 planted long bodies and the long file, found: {errors}")
        errors, _ = check_sources(src)
        found = " ".join(errors)
        for plant in (f"{at('<study/check.hpp>')} #include <study/check.hpp>", f"{at('<png.h>')} #include <png.h> in gpu/",
                      "fine.cpp:2: #include <vulkan/vulkan.h> in io/", "fine.cpp:4: io/ includes gpu/"):
            if plant not in found:
                missed.append(plant)
        if len(errors) != 4:
            missed.append(f"exactly the 4 planted includes, found: {errors}")
    return missed


def main() -> int:
    root = pathlib.Path(sys.argv[1])
    lengths = len(sys.argv) == 4 and sys.argv[2] == "--function-lines"
    limit = int(sys.argv[3]) if lengths else 80
    missed = self_test(limit)
    for m in missed:
        print(f"self-test: missed the plant: {m}")
    if lengths:
        errors, files, bodies = check_function_lengths(root / "src", limit)
        what = f"function length ({files} files, {bodies} function bodies read)"
    else:
        errors, files = check_sources(root / "src")
        errors += check_shaders(root / "shaders")
        what = f"layering ({files} files read)"
    for e in errors:
        print(e)
    print(f"{what}: {len(errors)} violations")
    return 1 if errors or missed or files == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
