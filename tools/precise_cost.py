#!/usr/bin/python3
"""What `precise` costs in instructions: the frames kernel
(shaders/kernels/onb_frames.comp) per method, compiled by glslangValidator
and by glslc -O, with onb.glsl as shipped (precise) and with
ONB_ALLOW_CONTRACTION, then specialised to the method and optimised by
`spirv-opt -O`. Prints, per method and variant, the instructions in the
module's functions, its float operations and its Fma; the bench's ALU net
(docs/bench.md) gives the same comparison in nanoseconds.

Usage: tools/precise_cost.py [GLSLANG [GLSLC [SPIRV_OPT [SPIRV_DIS]]]]
"""
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
METHODS = ["branchless", "revised", "frisvad", "hughes-moller", "frisvad-max", "stark", "continuous"]
FLOAT_OPS = ("OpFAdd", "OpFSub", "OpFMul", "OpFDiv", "OpFNegate", "OpVectorTimesScalar", "OpDot")


def counts(spirv_dis, spv):
    text = subprocess.run([spirv_dis, spv], check=True, capture_output=True, text=True).stdout
    body, inside = [], False
    for line in text.splitlines():
        if " OpFunction " in line or line.strip().startswith("OpFunction "):
            inside = True
        if inside and line.strip():
            body.append(line)
        if "OpFunctionEnd" in line:
            inside = False
    ops = [l.split("= ")[-1].split()[0] if "= " in l else l.split()[0] for l in body]
    return len(body), sum(op in FLOAT_OPS for op in ops), sum("Fma" in l for l in body)


def main(argv):
    defaults = ["glslangValidator", "glslc", "spirv-opt", "spirv-dis"]
    glslang, glslc, spirv_opt, spirv_dis = argv[1:5] + defaults[len(argv[1:5]):]
    s, k = os.path.join(ROOT, "shaders"), os.path.join(ROOT, "shaders", "kernels")
    src = os.path.join(k, "onb_frames.comp")
    compilers = {"glslangValidator": [glslang, "-V", "--target-env", "vulkan1.1", "-I" + s, "-I" + k, src],
                 "glslc -O": [glslc, "-O", "--target-env=vulkan1.1", "-I" + s, "-I" + k, src]}
    print(f"{'method':14} {'compiler':17} {'precise: instr, float ops, Fma':>32} {'contracted: instr, float ops, Fma':>35}")
    with tempfile.TemporaryDirectory() as tmp:
        for i, m in enumerate(METHODS):
            for cname, cmd in compilers.items():
                row = []
                for define in ([], ["-DONB_ALLOW_CONTRACTION"]):
                    raw, opt = os.path.join(tmp, "raw.spv"), os.path.join(tmp, "opt.spv")
                    subprocess.run(cmd + define + ["-o", raw], check=True, capture_output=True)
                    subprocess.run([spirv_opt, "--set-spec-const-default-value", f"1:{i}", "--freeze-spec-const", "-O",
                                    raw, "-o", opt], check=True)
                    row.append(counts(spirv_dis, opt))
                (a, b) = row
                print(f"{m:14} {cname:17} {a[0]:>20} {a[1]:>5} {a[2]:>4} {b[0]:>23} {b[1]:>5} {b[2]:>4}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
