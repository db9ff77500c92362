#!/usr/bin/python3
"""The twins kept in step where no bit is checked (issue 37), with no device:
the includes in every language (shaders/onb*.glsl, .hlsl, .wgsl, onb.slang)
and src/onb/method.hpp must agree on

  * the public function names, and their arity between GLSL and HLSL (WGSL
    returns what the others write to out parameters, so only names there);
  * the ONB_METHOD_* ids;
  * the fallback for an id that is no method (branchless, everywhere);
  * the version: ONB_VERSION_MAJOR/MINOR/PATCH equal to CMake's project();

and every path cited in a comment of shaders/, src/ and tools/ must exist.
Then it plants drift in a copy, each of which must fail it: a renamed
function, an id off by one, a stale path.

Usage: parity_test.py ROOT
"""
import os
import re
import shutil
import sys
import tempfile

# Helpers that exist in one language only, and why.
ONLY_HLSL = {"onb_tangent_bits": "HLSL has no bitfieldExtract", "onb_tangent_ldexp": "HLSL's ldexp rounds on some compilers"}
ONLY_WGSL = {"onb_basis": "WGSL has no out parameters, so the method switch is public there",
             "onb_tangent_sign_i": "WGSL has no overloads (GLSL/HLSL onb_tangent_sign(int))",
             "onb_tangent_sign_f": "WGSL has no overloads (GLSL/HLSL onb_tangent_sign(float))"}
ONLY_GLSL_HLSL = {"onb_tangent_sign": "overloaded; WGSL spells it onb_tangent_sign_i and _f"}
C_FUNCTION = re.compile(r"^[A-Za-z_][\w]*\s+(onb_\w+)\s*\(([^)]*)\)", re.M)
WGSL_FUNCTION = re.compile(r"^fn\s+(onb_\w+)\s*\(", re.M)
CITED = re.compile(r"(?<![\w/.-])((?:tests|tools|shaders|src|docs|cmake)/[\w./-]*[\w/])")


def read(root, rel):
    with open(os.path.join(root, rel), encoding="utf-8") as f:
        return f.read()


def c_functions(text):
    """name -> sorted arities of its overloads."""
    out = {}
    for name, params in C_FUNCTION.findall(text):
        params = params.strip()
        arity = 0 if params in ("", "void") else params.count(",") + 1
        out.setdefault(name, []).append(arity)
    return {k: sorted(v) for k, v in out.items()}


def check_functions(root):
    problems = []
    for base in ("onb", "onb_tangent"):
        glsl = c_functions(read(root, f"shaders/{base}.glsl"))
        hlsl = c_functions(read(root, f"shaders/{base}.hlsl"))
        wgsl = set(WGSL_FUNCTION.findall(read(root, f"shaders/{base}.wgsl")))
        for name in sorted(set(glsl) | set(hlsl)):
            if name in ONLY_HLSL and name not in glsl:
                continue
            if name not in glsl or name not in hlsl:
                problems.append(f"{base}: {name} is in {'GLSL' if name in glsl else 'HLSL'} only")
            elif glsl[name] != hlsl[name]:
                problems.append(f"{base}: {name} takes {glsl[name]} arguments in GLSL, {hlsl[name]} in HLSL")
        for name in sorted(set(glsl) - set(ONLY_GLSL_HLSL)):
            if name not in wgsl:
                problems.append(f"{base}: {name} is in GLSL and HLSL but not in WGSL")
        for name in sorted(wgsl - set(glsl) - set(ONLY_WGSL)):
            problems.append(f"{base}: {name} is in WGSL only")
    return problems


def ids(text, pattern):
    return {m.group(1).lower(): int(m.group(2)) for m in re.finditer(pattern, text, re.M)}


def check_ids(root):
    # src/onb/method.hpp's enum is the record; every include must agree with it.
    want = method_enum(root)
    if sorted(want.values()) != list(range(len(want))):
        return [f"src/onb/method.hpp: the method ids {want} are not 0, 1, 2, ... in turn"]
    found = {
        "onb.glsl": ids(read(root, "shaders/onb.glsl"), r"#define ONB_METHOD_(\w+)\s+(\d+)"),
        "onb.hlsl": ids(read(root, "shaders/onb.hlsl"), r"#define ONB_METHOD_(\w+)\s+(\d+)"),
        "onb.wgsl": ids(read(root, "shaders/onb.wgsl"), r"const ONB_METHOD_(\w+): i32 = (\d+);"),
    }
    return [f"{where}: method ids {got}, expected {want}" for where, got in found.items() if got != want]


SWITCHES = ("shaders/kernels/onb_method.glsl", "shaders/kernels/onb_method.hlsl", "shaders/onb_tangent.glsl",
            "shaders/onb_tangent.hlsl", "shaders/kernels/onb_frames.comp.slang", "shaders/onb.wgsl")


def method_enum(root):
    """name -> id of src/onb/method.hpp's Method enum (the record)."""
    enum = re.search(r"enum class Method : int \{(.*?)\};", read(root, "src/onb/method.hpp"), re.S).group(1)
    return ids(enum, r"^\s+(\w+) = (\d+),")


def check_fallback(root):
    """The default: of every method switch is branchless."""
    problems = []
    for rel in SWITCHES:
        defaults = re.findall(r"default:\s*\{?\s*(?:return\s+)?onb_(\w+)\(", read(root, rel))
        if not defaults or any(d != "branchless" for d in defaults):
            problems.append(f"{rel}: an unknown method id falls back to {defaults or 'nothing'}, not branchless")
    return problems


def check_limits(root):
    """The accuracy kernel scores at most MAX_METHODS methods at once: every one."""
    m = re.search(r"const uint MAX_METHODS = (\d+)u;", read(root, "shaders/kernels/onb_accuracy.comp"))
    n = len(method_enum(root))
    if not m or int(m.group(1)) != n:
        return [f"shaders/kernels/onb_accuracy.comp: MAX_METHODS is {m and m.group(1)}, not the {n} methods"]
    return []


def check_cases(root):
    """Every method switch has a case for every method but the default: a
    missing one would run branchless silently."""
    want = set(method_enum(root)) - {"branchless"}
    problems = []
    for rel in SWITCHES:
        text = read(root, rel)
        cases = {c.lower() for c in re.findall(r"case\s+(?:ONB_METHOD_|onb_id_)(\w+)\s*:", text)}
        # Each case must call its own method.
        for c, f in re.findall(r"case\s+(?:ONB_METHOD_|onb_id_)(\w+)\s*:\s*\{?\s*(?:return\s+)?onb_(\w+)\(", text):
            if c.lower() != f:
                problems.append(f"{rel}: the case of {c.lower()} calls onb_{f}")
        if want - cases:
            problems.append(f"{rel}: no case for {', '.join(sorted(want - cases))}")
    return problems


def check_version(root):
    m = re.search(r"project\(onb VERSION (\d+)\.(\d+)\.(\d+)", read(root, "CMakeLists.txt"))
    want = tuple(int(x) for x in m.groups())
    problems = []
    for rel, pattern in (("shaders/onb.glsl", r"#define ONB_VERSION_{} (\d+)"),
                         ("shaders/onb.hlsl", r"#define ONB_VERSION_{} (\d+)"),
                         ("src/onb/onb.hpp", r"#define ONB_VERSION_{} (\d+)"),
                         ("shaders/onb.wgsl", r"const ONB_VERSION_{}: i32 = (\d+);")):
        text = read(root, rel)
        got = []
        for part in ("MAJOR", "MINOR", "PATCH"):
            hit = re.search(pattern.format(part), text)
            got.append(int(hit.group(1)) if hit else None)
        if tuple(got) != want:
            problems.append(f"{rel}: version {got}, CMake says {list(want)}")
    if "onb_version_major = ONB_VERSION_MAJOR" not in read(root, "shaders/onb.slang"):
        problems.append("shaders/onb.slang: no onb_version_major constant from ONB_VERSION_MAJOR")
    return problems


def comments(text, ext):
    if ext in (".py", ".sh", ".cmake", ".txt"):
        return "\n".join(l.split("#", 1)[1] for l in text.splitlines() if "#" in l)
    return "\n".join(l.split("//", 1)[1] for l in text.splitlines() if "//" in l)


def check_paths(root):
    problems = []
    for top in ("shaders", "src", "tools"):
        for dirpath, _, names in os.walk(os.path.join(root, top)):
            for n in sorted(names):
                ext = os.path.splitext(n)[1]
                if ext not in (".glsl", ".hlsl", ".wgsl", ".slang", ".comp", ".frag", ".vert", ".cpp", ".hpp", ".py",
                               ".sh", ".js") and not n.endswith(".comp.hlsl"):
                    continue
                path = os.path.join(dirpath, n)
                with open(path, encoding="utf-8", errors="replace") as f:
                    cited = CITED.findall(comments(f.read(), ext))
                for c in cited:
                    c = c.rstrip(".")
                    if "<" in c or "*" in c or c.endswith("/X"):
                        continue
                    if not os.path.exists(os.path.join(root, c)):
                        problems.append(f"{os.path.relpath(path, root)}: cites {c}, which does not exist")
    return problems


def check(root):
    return check_functions(root) + check_ids(root) + check_fallback(root) + check_cases(root) + check_limits(root) + check_version(root) + check_paths(root)


def planted(root, tmp, rel, old, new):
    copy = os.path.join(tmp, "copy")
    if os.path.exists(copy):
        shutil.rmtree(copy)
    for top in ("shaders", "src", "tools"):
        shutil.copytree(os.path.join(root, top), os.path.join(copy, top))
    for top in ("tests", "docs", "cmake"):
        os.makedirs(os.path.join(copy, top), exist_ok=True)
    for keep in ("CMakeLists.txt",):
        shutil.copy(os.path.join(root, keep), copy)
    # Paths the comments cite outside the copied folders stay resolvable.
    for top in ("tests", "docs", "cmake"):
        shutil.rmtree(os.path.join(copy, top))
        os.symlink(os.path.join(root, top), os.path.join(copy, top))
    p = os.path.join(copy, rel)
    text = open(p, encoding="utf-8").read()
    if old not in text:
        return None
    open(p, "w", encoding="utf-8").write(text.replace(old, new, 1))
    return check(copy)


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    root = argv[1]
    problems = check(root)
    for p in problems:
        print("FAIL:", p)
    plants = [("a renamed function", "shaders/onb.hlsl", "void onb_stark(", "void onb_stark2(", "onb_stark"),
              ("an id off by one", "shaders/onb.wgsl", "const ONB_METHOD_STARK: i32 = 5;",
               "const ONB_METHOD_STARK: i32 = 6;", "method ids"),
              ("a stale path", "shaders/onb.glsl", "// onb.glsl — ", "// tests/wgsl/harness.wgsl: onb.glsl — ",
               "tests/wgsl/harness.wgsl"),
              ("another fallback", "shaders/onb.wgsl", "default: { return onb_branchless(n); }",
               "default: { return onb_continuous(n); }", "falls back"),
              ("a switch without a method", "shaders/onb_tangent.glsl",
               "    case ONB_METHOD_BRANCHLESS_EXACT: onb_branchless_exact(n, b1, b2); break;\n", "", "no case for"),
              ("a case calling another method", "shaders/kernels/onb_method.hlsl",
               "case ONB_METHOD_STARK: onb_stark(", "case ONB_METHOD_STARK: onb_continuous(", "calls onb_")]
    missed = 0
    with tempfile.TemporaryDirectory() as tmp:
        for what, rel, old, new, expect in plants:
            found = planted(root, tmp, rel, old, new)
            if found is None or not any(expect in f for f in found):
                print(f"FAIL (plant): {what} in {rel} was not caught: {found}")
                missed += 1
    print(f"parity: functions, ids, fallback, every switch's cases, version and cited paths; {len(problems)} problems, "
          f"{len(plants) - missed} of {len(plants)} plants caught")
    return 1 if problems or missed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
