#!/usr/bin/python3
"""The expression each stored component of a frames kernel computes, rebuilt
from its SPIR-V by symbolic execution: what proves that every language and
compiler runs one operation order (issue 34).

The kernel (shaders/kernels/onb_frames.comp and its twins) reads a normal
from its first buffer and stores b1 and b2, six floats, into its second. The
executor runs invocation 0 with first = guard = 0 and count = 1, so every
integer is concrete, and the normal is the three symbols x, y, z. Float
operations build expression text; a branch on a symbolic condition runs both
sides and merges what they leave as select(condition, then, else), as OpSelect
and OpPhi do, so branches and selects are kept as conditions and compared
alike. Operands of + and * are sorted (IEEE addition and multiplication are
commutative), nothing else is rewritten.

It also reports, over the whole module, every Fma and every float arithmetic
instruction without NoContraction.

Usage: spirv_expressions.py SPIRV_DIS KERNEL.spv METHOD_ID
  prints six lines, the expressions of b1.x b1.y b1.z b2.x b2.y b2.z, and
  then 'fma N' and 'uncontracted N' (instructions of the module).
"""
import re
import struct
import subprocess
import sys

FLOAT_ARITH = {"OpFAdd", "OpFSub", "OpFMul", "OpFDiv", "OpFRem", "OpFMod", "OpVectorTimesScalar",
               "OpMatrixTimesScalar", "OpMatrixTimesVector", "OpVectorTimesMatrix", "OpMatrixTimesMatrix", "OpDot"}
BINARY = {"OpFAdd": "+", "OpFSub": "-", "OpFMul": "*", "OpFDiv": "/", "OpFRem": "rem", "OpFMod": "mod"}
COMMUTATIVE = {"+", "*"}
COMPONENTWISE = {"FAbs", "FSign", "Floor", "Ceil", "Trunc", "Round", "RoundEven", "Fract", "Sqrt", "InverseSqrt",
                 "FMin", "FMax", "NMin", "NMax", "FClamp", "NClamp", "Ldexp", "FMix", "Step", "SmoothStep", "Exp2",
                 "Log2", "Pow", "SAbs", "SMin", "SMax", "UMin", "UMax", "SClamp", "UClamp", "Fma"}
COMPARE = {"OpFOrdLessThan": "<", "OpFOrdGreaterThan": ">", "OpFOrdLessThanEqual": "<=",
           "OpFOrdGreaterThanEqual": ">=", "OpFOrdEqual": "==", "OpFOrdNotEqual": "!=",
           "OpFUnordLessThan": "u<", "OpFUnordGreaterThan": "u>", "OpFUnordLessThanEqual": "u<=",
           "OpFUnordGreaterThanEqual": "u>=", "OpFUnordEqual": "u==", "OpFUnordNotEqual": "u!="}
# Unordered comparisons are the negations of ordered ones: !(a < b) is a u>= b.
NEGATE = {"<": "u>=", ">": "u<=", "<=": "u>", ">=": "u<", "==": "u!=", "!=": "u==",
          "u<": ">=", "u>": "<=", "u<=": ">", "u>=": "<", "u==": "!=", "u!=": "=="}
INT_BINARY = {"OpIAdd": lambda a, b: a + b, "OpISub": lambda a, b: a - b, "OpIMul": lambda a, b: a * b,
              "OpUDiv": lambda a, b: a // b, "OpSDiv": lambda a, b: int(a / b), "OpUMod": lambda a, b: a % b,
              "OpBitwiseAnd": lambda a, b: a & b, "OpBitwiseOr": lambda a, b: a | b,
              "OpBitwiseXor": lambda a, b: a ^ b, "OpShiftLeftLogical": lambda a, b: a << b,
              "OpShiftRightLogical": lambda a, b: a >> b, "OpShiftRightArithmetic": lambda a, b: a >> b,
              "OpIEqual": lambda a, b: a == b, "OpINotEqual": lambda a, b: a != b,
              "OpULessThan": lambda a, b: a < b, "OpSLessThan": lambda a, b: a < b,
              "OpUGreaterThan": lambda a, b: a > b, "OpSGreaterThan": lambda a, b: a > b,
              "OpULessThanEqual": lambda a, b: a <= b, "OpSLessThanEqual": lambda a, b: a <= b,
              "OpUGreaterThanEqual": lambda a, b: a >= b, "OpSGreaterThanEqual": lambda a, b: a >= b,
              "OpLogicalAnd": lambda a, b: a and b, "OpLogicalOr": lambda a, b: a or b,
              "OpLogicalEqual": lambda a, b: a == b, "OpLogicalNotEqual": lambda a, b: a != b}
INT_SYMBOL = {"OpBitwiseAnd": "&", "OpBitwiseOr": "|", "OpBitwiseXor": "^", "OpLogicalAnd": "and",
              "OpLogicalOr": "or", "OpIAdd": "i+", "OpISub": "i-", "OpIMul": "i*", "OpShiftLeftLogical": "<<",
              "OpShiftRightLogical": ">>", "OpIEqual": "i==", "OpINotEqual": "i!=", "OpLogicalEqual": "b==",
              "OpLogicalNotEqual": "b!="}


class Unsupported(Exception):
    pass


def parse(text):
    """Instructions as (result id or None, opcode, operands)."""
    out = []
    for line in text.splitlines():
        line = line.split(";", 1)[0].strip() if not line.lstrip().startswith("OpString") else line.strip()
        if not line:
            continue
        m = re.match(r"(%\w+) = (Op\w+)\s*(.*)", line)
        if m:
            out.append((m.group(1), m.group(2), tokens(m.group(3))))
        else:
            op, _, rest = line.partition(" ")
            out.append((None, op, tokens(rest)))
    return out


def tokens(s):
    return re.findall(r'"[^"]*"|\S+', s)


def float_text(token, bits=32):
    """A float literal as the exact float32 it denotes, in hex (one spelling per value)."""
    v = float.fromhex(token) if "0x" in token.lower() else float(token)
    return struct.unpack("<f", struct.pack("<f", v))[0].hex()


class Module:
    def __init__(self, text):
        self.ins = parse(text)
        self.types, self.consts, self.names, self.functions = {}, {}, {}, {}
        self.no_contraction, self.spec_ids, self.builtins, self.bindings = set(), {}, {}, {}
        self.ext = {}
        self.globals = {}
        self.fma = 0
        current = None
        for i, (rid, op, args) in enumerate(self.ins):
            if op == "OpDecorate":
                if args[1] == "NoContraction":
                    self.no_contraction.add(args[0])
                elif args[1] == "SpecId":
                    self.spec_ids[args[0]] = int(args[2])
                elif args[1] == "BuiltIn":
                    self.builtins[args[0]] = args[2]
                elif args[1] == "Binding":
                    self.bindings[args[0]] = int(args[2])
            elif op == "OpExtInstImport":
                self.ext[rid] = args[0].strip('"')
            elif op.startswith("OpType"):
                self.types[rid] = (op, args)
            elif op in ("OpConstant", "OpSpecConstant", "OpConstantTrue", "OpConstantFalse", "OpSpecConstantTrue",
                        "OpSpecConstantFalse", "OpConstantComposite", "OpConstantNull", "OpSpecConstantComposite",
                        "OpUndef") and current is None:
                self.consts[rid] = (op, args)
            elif op == "OpVariable" and current is None:
                self.globals[rid] = args
            elif op == "OpFunction":
                current = rid
                self.functions[rid] = {"params": [], "blocks": {}, "order": [], "start": i}
            elif op == "OpFunctionParameter":
                self.functions[current]["params"].append(rid)
            elif op == "OpFunctionEnd":
                current = None
            elif op == "OpLabel":
                f = self.functions[current]
                f["blocks"][rid] = []
                f["order"].append(rid)
                block = rid
            elif current is not None:
                self.functions[current]["blocks"][block].append((rid, op, args))
            if op == "OpExtInst" and args[2] == "Fma":
                self.fma += 1
        self.uncontracted = [rid for rid, op, args in self.ins if op in FLOAT_ARITH and rid not in self.no_contraction]
        self.entry = next(args[1] for rid, op, args in self.ins if op == "OpEntryPoint")

    def is_float(self, type_id):
        t = self.types[type_id]
        if t[0] == "OpTypeFloat":
            return True
        if t[0] in ("OpTypeVector", "OpTypeMatrix"):
            return self.is_float(t[1][0])
        return False

    def components(self, type_id):
        t = self.types[type_id]
        return int(t[1][1]) if t[0] in ("OpTypeVector", "OpTypeMatrix") else 1


def sort2(a, b):
    return (a, b) if a <= b else (b, a)


SELECTS = {}  # the text of a select -> (condition, then, else), to simplify nested ones


def select(cond, a, b):
    if cond is True:
        return a
    if cond is False:
        return b
    if isinstance(a, tuple) != isinstance(b, tuple):  # an undefined composite against a defined one
        a, b = (a if isinstance(a, tuple) else (a,) * len(b)), (b if isinstance(b, tuple) else (b,) * len(a))
    if not isinstance(a, tuple):
        # Under c, any select(c, p, q) inside is p; under not c, it is q.
        a, b = assume(a, cond, 1), assume(b, cond, 2)
    if a is True and b is False:
        return cond
    if a is False and b is True:
        return negate(cond)
    # Short-circuit && and || as branches (GLSL) and as OpLogicalAnd/Or (HLSL)
    # are the same condition: c ? d : c is c && d, and c ? c : d is c || d.
    if isinstance(cond, str) and b == cond and isinstance(a, str) and a.startswith("("):
        return int_op("OpLogicalAnd", cond, a)
    if isinstance(cond, str) and a == cond and isinstance(b, str) and b.startswith("("):
        return int_op("OpLogicalOr", cond, b)
    if isinstance(a, tuple) or isinstance(b, tuple):
        return tuple(select(cond, p, q) for p, q in zip(a, b))
    if a == b:
        return a
    m = re.fullmatch(r"not\((.*)\)", cond)
    if m and balanced(m.group(1)):
        return select(m.group(1), b, a)
    text = f"select({cond}, {a}, {b})"
    SELECTS[text] = (cond, a, b)
    return text


def assume(text, cond, side):
    """`text` with every select on `cond` inside it replaced by its side (1: then, 2: else)."""
    if not isinstance(text, str) or "select(" not in text:
        return text
    changed = True
    while changed:
        changed = False
        for sel, (c, p, q) in list(SELECTS.items()):
            if c == cond and sel in text:
                text = text.replace(sel, str(p if side == 1 else q))
                changed = True
    return text


def balanced(s):
    depth = 0
    for c in s:
        depth += {"(": 1, ")": -1}.get(c, 0)
        if depth < 0:
            return False
    return depth == 0


def negate(cond):
    if isinstance(cond, bool):
        return not cond
    m = re.fullmatch(r"\((.*) (u?(?:<=|>=|<|>|==|!=)) (.*)\)", cond)
    if m and balanced(m.group(1)) and balanced(m.group(3)) and m.group(1).count("(") == m.group(1).count(")"):
        return f"({m.group(1)} {NEGATE[m.group(2)]} {m.group(3)})"
    m = re.fullmatch(r"not\((.*)\)", cond)
    if m and balanced(m.group(1)):
        return m.group(1)
    return f"not({cond})"


class Executor:
    def __init__(self, module, method):
        self.m, self.method = module, method
        self.outputs = {}
        self.memory = {}     # (frame, variable) -> value
        self.frames = 0
        self.buffers = {}    # global variable -> role
        self.values = {}

    # -- constants and globals -------------------------------------------------
    def constant(self, rid):
        op, args = self.m.consts[rid]
        if rid in self.m.spec_ids and self.m.spec_ids[rid] == 1:
            return self.method  # METHOD
        if op in ("OpConstantTrue", "OpSpecConstantTrue"):
            return True
        if op in ("OpConstantFalse", "OpSpecConstantFalse"):
            return False
        if op in ("OpConstant", "OpSpecConstant"):
            t = self.m.types[args[0]]
            if t[0] == "OpTypeFloat":
                return float_text(args[1])
            return int(args[1], 0)
        if op in ("OpConstantComposite", "OpSpecConstantComposite"):
            return tuple(self.value(a, {}) for a in args[1:])
        if op == "OpConstantNull":
            return self.zero(args[0])
        return "undef"

    def zero(self, type_id):
        t = self.m.types[type_id]
        if t[0] == "OpTypeFloat":
            return float_text("0")
        if t[0] in ("OpTypeVector", "OpTypeMatrix", "OpTypeArray"):
            n = int(t[1][1]) if t[0] != "OpTypeArray" else self.constant(t[1][1])
            return tuple(self.zero(t[1][0]) for _ in range(n))
        if t[0] == "OpTypeStruct":
            return tuple(self.zero(a) for a in t[1])
        if t[0] == "OpTypeBool":
            return False
        return 0

    def value(self, rid, env):
        if rid in env:
            return env[rid]
        if rid in self.m.consts:
            return self.constant(rid)
        raise Unsupported(f"value {rid} is not defined")

    # -- memory ---------------------------------------------------------------
    def load(self, ptr, state):
        base, path = ptr
        if base[0] == "global":
            return self.load_global(base[1], path)
        v = state.get(base, "undef")
        for i in path:
            v = v[i] if isinstance(v, tuple) else "undef"
        return v

    def store(self, ptr, value, state):
        base, path = ptr
        if base[0] == "global":
            return self.store_global(base[1], path, value, state)
        state[base] = self.put(state.get(base, "undef"), list(path), value, base, state)

    def put(self, old, path, value, base, state):
        if not path:
            return self.guarded(value, old, state)
        if not isinstance(old, tuple):
            raise Unsupported(f"store into an unknown composite of {base}")
        i = path[0]
        return old[:i] + (self.put(old[i], path[1:], value, base, state),) + old[i + 1:]

    def guarded(self, new, old, state):
        # After a return on some paths, a store happens only on the others;
        # over an undefined value it is simply the new one (an undefined
        # value may be anything).
        returned = state.get("returned", False)
        return new if returned is False or is_undef(old) else select(returned, old, new)

    def load_global(self, var, path):
        role = self.role(var)
        if role == "builtin":
            return (0, 0, 0)[path[0]] if path else (0, 0, 0)
        if role == "push":  # first, count, guard
            return (0, 1, 0)[path[-1]] if path else (0, 1, 0)
        if role == "input":
            index = path[-1]
            return ("x", "y", "z")[index]
        raise Unsupported(f"load from {var} ({role})")

    def store_global(self, var, path, value, state):
        if self.role(var) != "output":
            raise Unsupported(f"store to {var}")
        k = path[-1]
        self.outputs[k] = self.guarded(value, self.outputs.get(k, "unset"), state)

    def role(self, var):
        if var in self.m.builtins:
            return "builtin"
        storage = self.m.globals[var][1]
        if storage == "PushConstant":
            return "push"
        if storage in ("StorageBuffer", "Uniform"):
            return {0: "input", 1: "output"}[self.m.bindings[var]]
        if storage == "Input":
            return "builtin"
        raise Unsupported(f"global {var} of storage {storage}")

    # -- execution ------------------------------------------------------------
    def call(self, fid, args, state):
        f = self.m.functions[fid]
        self.frames += 1
        frame = self.frames
        env = dict(zip(f["params"], args))
        saved = state.get("returned", False), state.get("retval")
        state["returned"], state["retval"] = False, None
        self.run(f, f["order"][0], None, env, state, frame)
        ret = state["retval"]
        state["returned"], state["retval"] = saved
        return ret

    def run(self, f, block, stop, env, state, frame, came_from=None):
        """Runs from `block` until `stop` (a merge block) or a return; the
        block it arrives from at `stop`."""
        while block != stop:
            prev = block
            for rid, op, args in f["blocks"][block]:
                if op == "OpPhi":
                    pairs = list(zip(args[1::2], args[2::2]))
                    env[rid] = self.phi(pairs, came_from, env)
                    continue
                nxt = self.step(f, block, rid, op, args, env, state, frame)
                if nxt is not None:
                    kind = nxt[0]
                    if kind == "return":
                        return "returned"
                    if kind == "branch":
                        came_from, block = prev, nxt[1]
                        break
                    if kind == "merge":  # a selection: ran to its merge block
                        came_from, block = nxt[2], nxt[1]
                        break
            else:
                raise Unsupported(f"block {block} has no terminator")
        return came_from

    def phi(self, pairs, came_from, env):
        if isinstance(came_from, dict):  # arrived from two sides: select on the condition
            cond = came_from["cond"]
            by = dict((b, v) for v, b in pairs)
            a = self.value(by[came_from["then"]], env) if came_from["then"] in by else None
            b = self.value(by[came_from["else"]], env) if came_from["else"] in by else None
            if a is None or b is None:
                raise Unsupported("a phi whose incoming blocks are not the two sides of the selection")
            return select(cond, a, b)
        for v, b in pairs:
            if b == came_from:
                return self.value(v, env)
        raise Unsupported(f"phi with no incoming edge from {came_from}")

    def step(self, f, here, rid, op, args, env, state, frame):
        v = lambda a: self.value(a, env)
        if op == "OpSelectionMerge":
            state["__merge"] = args[0]
            return None
        if op == "OpLoopMerge":
            raise Unsupported("a loop")
        if op == "OpBranch":
            return ("branch", args[0])
        if op == "OpBranchConditional":
            return self.branch(f, here, v(args[0]), args[1], args[2], env, state, frame)
        if op == "OpSwitch":
            sel = v(args[0])
            if not isinstance(sel, int):
                raise Unsupported("a switch on a symbolic value")
            targets = dict(zip((int(a, 0) for a in args[2::2]), args[3::2]))
            state.pop("__merge", None)
            return ("branch", targets.get(sel, args[1]))
        if op in ("OpReturn", "OpReturnValue"):
            if op == "OpReturnValue":
                val = v(args[0])
                old = state.get("retval")
                state["retval"] = val if old is None else self.guarded(val, old, state)
            state["returned"] = True
            return ("return",)
        if op in ("OpUnreachable", "OpKill"):
            raise Unsupported(op)
        self.compute(rid, op, args, env, state, frame)
        return None

    def branch(self, f, here, cond, then, other, env, state, frame):
        merge = state.pop("__merge", None)
        if isinstance(cond, bool):
            return ("branch", then if cond else other)
        if merge is None:
            raise Unsupported("a conditional branch outside a selection construct")
        before = state.get("returned", False)
        s1 = {k: val for k, val in state.items()}
        s2 = {k: val for k, val in state.items()}
        env1, env2 = dict(env), dict(env)
        p1 = self.run(f, then, merge, env1, s1, frame, came_from=None) if then != merge else "edge"
        p2 = self.run(f, other, merge, env2, s2, frame, came_from=None) if other != merge else "edge"
        # The values defined on each side stay visible (phis name them).
        env.update(env1)
        env.update(env2)
        for key in set(s1) | set(s2):
            if key in ("__merge",):
                continue
            a, b = s1.get(key, "undef"), s2.get(key, "undef")
            state[key] = select(cond, a, b) if a is not None and b is not None else (a if b is None else b)
        r1, r2 = s1.get("returned", False), s2.get("returned", False)
        state["returned"] = simplify_or(before, cond, r1, r2)
        # A side that goes straight to the merge block arrives from this block.
        pred1 = here if p1 == "edge" else p1
        pred2 = here if p2 == "edge" else p2
        if pred1 == "returned" and pred2 != "returned":
            return ("merge", merge, pred2)
        if pred2 == "returned" and pred1 != "returned":
            return ("merge", merge, pred1)
        if pred1 == "returned":
            return ("return",)
        return ("merge", merge, {"cond": cond, "then": pred1, "else": pred2})

    def compute(self, rid, op, args, env, state, frame):
        v = lambda a: self.value(a, env)
        if op == "OpVariable":
            ptr = (("local", frame, rid), ())
            env[rid] = ptr
            if len(args) > 2:
                self.store(ptr, v(args[2]), state)
            return
        if op in ("OpAccessChain", "OpInBoundsAccessChain"):
            base = args[1]
            ptr = env[base] if base in env else (("global", base), ())
            idx = tuple(v(a) for a in args[2:])
            if not all(isinstance(i, int) for i in idx):
                raise Unsupported("a symbolic index")
            env[rid] = (ptr[0], ptr[1] + idx)
            return
        if op == "OpLoad":
            ptr = env[args[1]] if args[1] in env else (("global", args[1]), ())
            env[rid] = self.load(ptr, state)
            return
        if op == "OpStore":
            ptr = env[args[0]] if args[0] in env else (("global", args[0]), ())
            self.store(ptr, v(args[1]), state)
            return
        if op == "OpFunctionCall":
            env[rid] = self.call(args[1], [v(a) for a in args[2:]], state)
            return
        if op in ("OpLine", "OpNoLine", "OpName", "OpExtInstImport", "OpModuleProcessed"):
            return
        env[rid] = self.arith(op, args, v)

    def arith(self, op, args, v):
        t = args[0]
        if op in BINARY:
            return self.lanes(lambda a, b: bin_text(BINARY[op], a, b), v(args[1]), v(args[2]))
        if op == "OpFNegate":
            return lanes1(lambda a: f"(-{a})", v(args[1]))
        if op == "OpVectorTimesScalar":
            s = v(args[2])
            return tuple(bin_text("*", a, s) for a in v(args[1]))
        if op in COMPARE:
            return self.lanes(lambda a, b: f"({a} {COMPARE[op]} {b})", v(args[1]), v(args[2]))
        if op == "OpLogicalNot":
            return lanes1(negate, v(args[1]))
        if op in INT_BINARY:
            return self.lanes(lambda a, b: int_op(op, a, b), v(args[1]), v(args[2]))
        if op == "OpSelect":
            c, a, b = v(args[1]), v(args[2]), v(args[3])
            if isinstance(c, tuple):
                return tuple(select(ci, ai, bi) for ci, ai, bi in zip(c, a, b))
            return select(c, a, b)
        if op == "OpCompositeConstruct":
            parts = []
            for a in args[1:]:
                x = v(a)
                if isinstance(x, tuple) and self.m.types[t][0] == "OpTypeVector":
                    parts.extend(x)
                else:
                    parts.append(x)
            return tuple(parts)
        if op == "OpCompositeExtract":
            x = v(args[1])
            for i in args[2:]:
                x = x[int(i)]
            return x
        if op == "OpCompositeInsert":
            obj, x = v(args[1]), v(args[2])
            return insert(x, [int(i) for i in args[3:]], obj)
        if op == "OpVectorShuffle":
            a, b = v(args[1]), v(args[2])
            both = tuple(a) + tuple(b)
            return tuple(both[int(i)] if int(i) != 0xFFFFFFFF else "undef" for i in args[3:])
        if op == "OpCopyObject":
            return v(args[1])
        if op == "OpUndef":
            return "undef"
        if op == "OpBitcast":
            return lanes1(lambda a: f"bitcast({a})", v(args[1]))
        if op in ("OpConvertFToU", "OpConvertFToS", "OpConvertUToF", "OpConvertSToF", "OpUConvert", "OpSConvert",
                  "OpFConvert"):
            return lanes1(lambda a: a if isinstance(a, int) and op in ("OpUConvert", "OpSConvert") else f"{op[2:]}({a})",
                          v(args[1]))
        if op == "OpExtInst":
            name = args[2]
            operands = [v(a) for a in args[3:]]
            if name == "Fma":
                return self.lanes3(lambda a, b, c: f"fma({a}, {b}, {c})", *operands)
            if not any(isinstance(o, tuple) for o in operands):
                return f"{name}({', '.join(map(str, operands))})"
            if name in COMPONENTWISE:
                n = max(len(o) for o in operands if isinstance(o, tuple))
                lane = lambda o, k: o[k] if isinstance(o, tuple) else o
                return tuple(f"{name}({', '.join(str(lane(o, k)) for o in operands)})" for k in range(n))
            whole = f"{name}({', '.join(map(str, operands))})"  # Cross, Normalize, ...: component k of the whole
            return tuple(f"{whole}[{k}]" for k in range(self.m.components(t)))
        if op in ("OpDot", "OpMatrixTimesVector", "OpVectorTimesMatrix", "OpMatrixTimesScalar"):
            return f"{op[2:]}({', '.join(str(v(a)) for a in args[1:])})"
        if op in ("OpIsNan", "OpIsInf", "OpAny", "OpAll", "OpNot", "OpSNegate"):
            return lanes1(lambda a: f"{op[2:]}({a})", v(args[1]))
        raise Unsupported(op)

    def lanes(self, fn, a, b):
        if isinstance(a, tuple) and isinstance(b, tuple):
            return tuple(fn(p, q) for p, q in zip(a, b))
        if isinstance(a, tuple):
            return tuple(fn(p, b) for p in a)
        if isinstance(b, tuple):
            return tuple(fn(a, q) for q in b)
        return fn(a, b)

    def lanes3(self, fn, a, b, c):
        if isinstance(a, tuple):
            return tuple(fn(p, q, r) for p, q, r in zip(a, b, c))
        return fn(a, b, c)


def is_undef(v):
    return v in ("undef", "unset") or (isinstance(v, tuple) and all(is_undef(x) for x in v))


def lanes1(fn, a):
    return tuple(fn(p) for p in a) if isinstance(a, tuple) else fn(a)


def insert(x, path, obj):
    if not path:
        return x
    i = path[0]
    return obj[:i] + (insert(x, path[1:], obj[i]),) + obj[i + 1:]


def bin_text(sym, a, b):
    if sym in COMMUTATIVE:
        a, b = sort2(str(a), str(b))
    return f"({a} {sym} {b})"


def int_op(op, a, b):
    if isinstance(a, (int, bool)) and isinstance(b, (int, bool)) and not isinstance(a, str):
        r = INT_BINARY[op](a, b)
        return r & 0xFFFFFFFF if isinstance(r, int) and not isinstance(r, bool) else r
    if op == "OpLogicalAnd":
        if a is False or b is False:
            return False
        if a is True:
            return b
        if b is True:
            return a
    if op == "OpLogicalOr":
        if a is True or b is True:
            return True
        if a is False:
            return b
        if b is False:
            return a
    fmt = lambda x: hex(x) if isinstance(x, int) and not isinstance(x, bool) else str(x)
    a, b = fmt(a), fmt(b)
    if op in ("OpLogicalAnd", "OpLogicalOr", "OpBitwiseAnd", "OpBitwiseOr", "OpLogicalEqual", "OpIEqual"):
        a, b = sort2(a, b)
    return f"({a} {INT_SYMBOL.get(op, op)} {b})"


def simplify_or(before, cond, r1, r2):
    if r1 is False and r2 is False:
        return before
    merged = select(cond, r1, r2)
    if before is False:
        return merged
    return f"({before} or {merged})"


def expressions(spirv_dis, spv, method):
    text = subprocess.run([spirv_dis, "--raw-id", spv], check=True, capture_output=True, text=True).stdout
    m = Module(text)
    ex = Executor(m, method)
    ex.call(m.entry, [], {})
    return [ex.outputs.get(k, "unset") for k in range(6)], m.fma, len(m.uncontracted)


def main(argv):
    if len(argv) != 4:
        print(__doc__)
        return 2
    outs, fma, uncontracted = expressions(argv[1], argv[2], int(argv[3]))
    for e in outs:
        print(e)
    print("fma", fma)
    print("uncontracted", uncontracted)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
