#!/usr/bin/python3
"""One operation order in every language and compiler, proven on the SPIR-V
(issue 34): the frames kernel in GLSL (glslangValidator, and glslc -O as
release builds use it), HLSL (glslang's front end with and without -Od) and
Slang (where slangc is given) is symbolically executed per method
(tests/spirv_expressions.py), and for each method of src/onb/method.hpp:

  * every variant computes the same expression for each stored component;
  * the module has no Fma;
  * every float arithmetic instruction carries NoContraction.

Then the plants, each of which must fail it: a * b * c reassociated to
a * (b * c) in onb.hlsl's branchless; onb.glsl compiled by glslc -O with
ONB_ALLOW_CONTRACTION (the opt-in must give the compiler its fmas back).

WGSL is not here: no SPIR-V backend of a WGSL compiler is at hand (wgpu's
naga is inside wgpu-native, which exposes no SPIR-V output); see docs/api.md.

Usage: spirv_expressions_test.py ROOT GLSLANG GLSLC SPIRV_DIS [SLANGC SLANG_SPIRV_DIS]
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import spirv_expressions  # noqa: E402

def _method_names():
    """The Method enum of src/onb/method.hpp (the methods' record), in id order, as the CLI names them."""
    hpp = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "src", "onb", "method.hpp")
    with open(hpp) as f:
        enum = re.search(r"enum class Method : int \{(.*?)\};", f.read(), re.S).group(1)
    pairs = sorted((int(i), n) for n, i in re.findall(r"(\w+) = (\d+),", enum))
    return [n.replace("_", "-") for _, n in pairs]


METHODS = _method_names()


def compile_variants(root, tools, out, shaders=None):
    """name -> .spv, each compiled as a user compiles it."""
    glslang, glslc, slangc = tools["glslang"], tools["glslc"], tools.get("slangc")
    s = shaders or os.path.join(root, "shaders")
    k = os.path.join(s, "kernels")
    inc = ["-I" + s, "-I" + k]
    jobs = {
        "glsl glslangValidator": [glslang, "-V", "--target-env", "vulkan1.1", *inc, os.path.join(k, "onb_frames.comp")],
        "glsl glslc -O": [glslc, "-O", "--target-env=vulkan1.1", *inc, os.path.join(k, "onb_frames.comp")],
        # The kernel onb loads where the device can round to nearest even by declaration.
        "glsl RTE glslangValidator": [glslang, "-V", "--target-env", "vulkan1.2", *inc,
                                      os.path.join(k, "onb_frames_rte.comp")],
        "hlsl glslangValidator": [glslang, "-V", "-D", "-S", "comp", "-e", "main", "--target-env", "vulkan1.1", *inc,
                                  os.path.join(k, "onb_frames.comp.hlsl")],
        "hlsl glslangValidator -Od": [glslang, "-V", "-D", "-S", "comp", "-e", "main", "-Od", "--target-env",
                                      "vulkan1.1", *inc, os.path.join(k, "onb_frames.comp.hlsl")],
    }
    if slangc:  # as tests/CMakeLists.txt and docs/api.md compile it: -fp-mode precise
        jobs["slang slangc -fp-mode precise"] = [slangc, os.path.join(k, "onb_frames.comp.slang"), "-target", "spirv",
                                                 "-entry", "main", "-stage", "compute", "-O0", "-fp-mode", "precise",
                                                 "-I", s]
    spvs = {}
    for name, cmd in jobs.items():
        spv = os.path.join(out, name.replace(" ", "_").replace("-", "") + ".spv")
        r = subprocess.run(cmd + ["-o", spv], capture_output=True, text=True)
        if r.returncode != 0:
            raise SystemExit(f"spirv_expressions_test: {name} failed: {(r.stdout + r.stderr).strip()[:400]}")
        spvs[name] = spv
    return spvs


def analyse(spirv_dis, spvs, slang_dis=None):
    """(method, variant) -> (six expressions, fma, uncontracted). Slang's
    SPIR-V needs a newer spirv-dis than Debian's (its OpSource)."""
    return {(m, v): spirv_expressions.expressions(slang_dis if v.startswith("slang") else spirv_dis, spv, i)
            for v, spv in spvs.items() for i, m in enumerate(METHODS)}


def failures(results, spvs):
    out = []
    first = next(iter(spvs))
    for v in spvs:
        _, fma, uncontracted = results[(METHODS[0], v)]
        if fma:
            out.append(f"{v}: {fma} Fma instructions")
        if uncontracted:
            out.append(f"{v}: {uncontracted} float operations without NoContraction")
    for m in METHODS:
        want = results[(m, first)][0]
        for v in spvs:
            got = results[(m, v)][0]
            for k, (a, b) in enumerate(zip(want, got)):
                if a != b:
                    out.append(f"{m}: component {k} of {v} differs from {first}: {b[:160]} against {a[:160]}")
                    break
    return out


def plant(root, tools, spirv_dis, tmp):
    """Each plant must be caught; returns what was not."""
    missed = []
    planted = os.path.join(tmp, "planted")
    shutil.copytree(os.path.join(root, "shaders"), planted)
    hlsl = os.path.join(planted, "onb.hlsl")
    text = open(hlsl).read()
    old = "ONB_PRECISE float b = n.x * n.y * a;\n    ONB_PRECISE float3 r1 = float3(1.0f + sgn"
    if old not in text:
        return ["the reassociation plant found no 'n.x * n.y * a' in onb.hlsl's branchless"]
    open(hlsl, "w").write(text.replace(old, old.replace("n.x * n.y * a", "n.x * (n.y * a)"), 1))
    spvs = compile_variants(root, {"glslang": tools["glslang"], "glslc": tools["glslc"]}, tmp, planted)
    found = failures(analyse(spirv_dis, spvs), spvs)
    if not any(f.startswith("branchless:") and "hlsl" in f for f in found):
        missed.append("a * (b * c) in onb.hlsl's branchless was not caught")
    if any(not f.startswith("branchless:") for f in found):
        missed.append(f"the reassociation plant touched other methods: {found}")
    spv = os.path.join(tmp, "contracted.spv")
    k = os.path.join(root, "shaders", "kernels")
    subprocess.run([tools["glslc"], "-O", "--target-env=vulkan1.1", "-DONB_ALLOW_CONTRACTION",
                    "-I" + os.path.join(root, "shaders"), "-I" + k, os.path.join(k, "onb_frames.comp"), "-o", spv],
                   check=True)
    _, fma, uncontracted = spirv_expressions.expressions(spirv_dis, spv, 0)
    if fma == 0 or uncontracted == 0:
        missed.append(f"ONB_ALLOW_CONTRACTION under glslc -O: {fma} Fma, {uncontracted} uncontracted (expected both > 0)")
    print(f"plant: ONB_ALLOW_CONTRACTION under glslc -O gives {fma} Fma and {uncontracted} uncontracted operations")
    return missed


def main(argv):
    if len(argv) < 5:
        print(__doc__)
        return 2
    root, glslang, glslc, spirv_dis = argv[1:5]
    slangc = argv[5] if len(argv) > 6 and argv[5] and argv[6] else None
    tools = {"glslang": glslang, "glslc": glslc, "slangc": slangc}
    with tempfile.TemporaryDirectory() as tmp:
        spvs = compile_variants(root, tools, tmp)
        results = analyse(spirv_dis, spvs, argv[6] if slangc else None)
        for m in METHODS:
            sizes = ", ".join(str(sum(len(e) for e in results[(m, v)][0])) for v in spvs)
            print(f"{m:14} the same six expressions in {len(spvs)} variants ({sizes} characters)")
        bad = failures(results, spvs)
        dis = subprocess.run([spirv_dis, spvs["glsl RTE glslangValidator"]], capture_output=True, text=True).stdout
        if "OpExecutionMode %main RoundingModeRTE 32" not in dis:
            bad.append("onb_frames_rte.comp declares no RoundingModeRTE for 32-bit floats")
        missed = plant(root, tools, spirv_dis, tmp)
    for f in bad:
        print("FAIL:", f)
    for f in missed:
        print("FAIL (plant):", f)
    print(f"spirv_expressions: {len(METHODS)} methods x {len(spvs)} variants ({', '.join(spvs)}); "
          f"{len(bad)} failures, {len(missed)} plants missed")
    return 1 if bad or missed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
