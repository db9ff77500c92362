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


def float_text(token):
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

    def components(self, type_id):
        t = self.types[type_id]
        return int(t[1][1]) if t[0] in ("OpTypeVector", "OpTypeMatrix") else 1


class E:
    """An expression node: an operator and its operands (E, int or bool).
    Leaves are E(name) for x, y, z and "undef", E("c", hex) for constants."""
    __slots__ = ("op", "args", "_text", "_hash")

    def __init__(self, op, *args):
        self.op, self.args = op, args
        self._text, self._hash = None, None

    def __eq__(self, other):
        return isinstance(other, E) and str(self) == str(other)

    def __hash__(self):
        if self._hash is None:
            self._hash = hash(str(self))
        return self._hash

    def __str__(self):
        if self._text is None:
            if not self.args:
                self._text = self.op
            elif self.op == "c":
                self._text = self.args[0]
            elif self.op in INFIX:
                self._text = f"({text(self.args[0])} {self.op} {text(self.args[1])})"
            elif self.op == "neg":
                self._text = f"(-{text(self.args[0])})"
            else:
                self._text = f"{self.op}({', '.join(text(a) for a in self.args)})"
        return self._text

    __repr__ = __str__


INFIX = {"+", "-", "*", "/", "<", "<=", "==", "u==", "and", "or", "&", "|", "^", "i+", "i-", "i*", "<<", ">>",
         "i==", "i!=", "b==", "b!="}
UNDEF = E("undef")


def text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return hex(v)
    return str(v)


def key(v):
    return text(v)


def mk(op, *args):
    """A node, lightly normalised: commutative operands sorted, comparisons as
    < <= == (swapped, or negated where unordered), logic on known booleans
    folded, selects on a known condition or between equal operands dropped."""
    if op in ("+", "*", "and", "or", "&", "|", "i==", "b==", "==", "u=="):
        args = tuple(sorted(args, key=key))
    if op in (">", ">="):
        return mk("<" if op == ">" else "<=", args[1], args[0])
    if op in ("u<", "u<=", "u>", "u>=", "!="):  # the negations of >=, >, <=, <, u==
        return mk("not", mk({"u<": ">=", "u<=": ">", "u>": "<=", "u>=": "<", "!=": "u=="}[op], *args))
    if op == "u!=":
        return mk("not", mk("==", *args))
    if op == "not":
        a = args[0]
        if isinstance(a, bool):
            return not a
        if isinstance(a, E) and a.op == "not":
            return a.args[0]
    if op in ("and", "or"):
        a, b = args
        absorbing, neutral = (False, True) if op == "and" else (True, False)
        if a is absorbing or b is absorbing:
            return absorbing
        if a is neutral:
            return b
        if b is neutral:
            return a
        if a == b:
            return a
    if op == "select":
        c, a, b = args
        if isinstance(c, bool):
            return a if c else b
        if a == b:
            return a
        if a is True and b is False:
            return c
        if a is False and b is True:
            return mk("not", c)
        if isinstance(c, E) and c.op == "not":
            return mk("select", c.args[0], b, a)
    return E(op, *args)


def select(cond, a, b):
    if isinstance(a, tuple) or isinstance(b, tuple):
        n = len(a) if isinstance(a, tuple) else len(b)
        a = a if isinstance(a, tuple) else (a,) * n
        b = b if isinstance(b, tuple) else (b,) * n
        return tuple(select(cond, p, q) for p, q in zip(a, b))
    return mk("select", cond, a, b)


# -- canonical form ----------------------------------------------------------
# Two compilers may place the same choice differently: select(c, x * A, x * B)
# against x * select(c, A, B), a branch with stores against an OpSelect, c && d
# as a branch. Per path the operations are the same, so the canonical form is
# a decision tree on the conditions' atoms (split on the smallest atom left,
# equal branches merged) whose leaves have no select at all.

def substitute(v, env, memo):
    if not isinstance(v, E) or not v.args:
        return v
    k = id(v)
    if k in memo:
        return memo[k][1]
    if v in env:
        out = env[v]
    else:
        out = mk(v.op, *(substitute(a, env, memo) for a in v.args))
        if isinstance(out, E) and out in env:
            out = env[out]
    memo[k] = (v, out)
    return out


def atoms(v, found):
    """The undecided conditions of every select in v."""
    if not isinstance(v, E) or not v.args:
        return
    if v.op == "select":
        cond_atoms(v.args[0], found)
    for a in v.args:
        atoms(a, found)


def cond_atoms(c, found):
    if isinstance(c, bool):
        return
    if c.op in ("and", "or", "not"):
        for a in c.args:
            cond_atoms(a, found)
    else:
        found.add(c)


def canonical(v, env=None):
    env = env or {}
    v = substitute(v, env, {})
    found = set()
    atoms(v, found)
    if not found:
        return text(v)
    # Atoms free of selects first, so that a choice made inside a condition
    # is decided before the condition itself.
    p = min(found, key=lambda a: ("select(" in str(a), str(a)))
    t = canonical(v, {**env, p: True})
    f = canonical(v, {**env, p: False})
    return t if t == f else f"if {p} then [{t}] else [{f}]"


class Executor:
    def __init__(self, module, method):
        self.m, self.method = module, method
        self.outputs = {}
        self.memory = {}     # (frame, variable) -> value
        self.frames = 0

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
                return E("c", float_text(args[1]))
            return int(args[1], 0)
        if op in ("OpConstantComposite", "OpSpecConstantComposite"):
            return tuple(self.value(a, {}) for a in args[1:])
        if op == "OpConstantNull":
            return self.zero(args[0])
        return UNDEF

    def zero(self, type_id):
        t = self.m.types[type_id]
        if t[0] == "OpTypeFloat":
            return E("c", float_text("0"))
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
        v = state.get(base, UNDEF)
        for i in path:
            v = v[i] if isinstance(v, tuple) else UNDEF
        return v

    def store(self, ptr, value, state):
        base, path = ptr
        if base[0] == "global":
            return self.store_global(base[1], path, value, state)
        state[base] = self.put(state.get(base, UNDEF), list(path), value, base, state)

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
            return (E("x"), E("y"), E("z"))[index]
        raise Unsupported(f"load from {var} ({role})")

    def store_global(self, var, path, value, state):
        if self.role(var) != "output":
            raise Unsupported(f"store to {var}")
        k = path[-1]
        self.outputs[k] = self.guarded(value, self.outputs.get(k, UNDEF), state)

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
        p1 = self.run(f, then, merge, env1, s1, frame) if then != merge else "edge"
        p2 = self.run(f, other, merge, env2, s2, frame) if other != merge else "edge"
        # The values defined on each side stay visible (phis name them).
        env.update(env1)
        env.update(env2)
        for key in set(s1) | set(s2):
            if key in ("__merge",):
                continue
            a, b = s1.get(key, UNDEF), s2.get(key, UNDEF)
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
            return lanes1(lambda a: mk("neg", a), v(args[1]))
        if op == "OpVectorTimesScalar":
            s = v(args[2])
            return tuple(bin_text("*", a, s) for a in v(args[1]))
        if op in COMPARE:
            return self.lanes(lambda a, b: mk(COMPARE[op], a, b), v(args[1]), v(args[2]))
        if op == "OpLogicalNot":
            return lanes1(lambda a: mk("not", a), v(args[1]))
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
            return tuple(both[int(i)] if int(i) != 0xFFFFFFFF else UNDEF for i in args[3:])
        if op == "OpCopyObject":
            return v(args[1])
        if op == "OpUndef":
            return UNDEF
        if op == "OpBitcast":
            return lanes1(lambda a: mk("bitcast", a), v(args[1]))
        if op in ("OpConvertFToU", "OpConvertFToS", "OpConvertUToF", "OpConvertSToF", "OpUConvert", "OpSConvert",
                  "OpFConvert"):
            return lanes1(lambda a: a if isinstance(a, int) and op in ("OpUConvert", "OpSConvert") else mk(op[2:], a),
                          v(args[1]))
        if op == "OpExtInst":
            name = args[2]
            operands = [v(a) for a in args[3:]]
            if name == "Fma":
                return self.lanes3(lambda a, b, c: f"fma({a}, {b}, {c})", *operands)
            if not any(isinstance(o, tuple) for o in operands):
                return mk(name, *operands)
            if name in COMPONENTWISE:
                n = max(len(o) for o in operands if isinstance(o, tuple))
                lane = lambda o, k: o[k] if isinstance(o, tuple) else o
                return tuple(mk(name, *(lane(o, k) for o in operands)) for k in range(n))
            whole = mk(name, *(mk("vec", *o) if isinstance(o, tuple) else o for o in operands))  # Cross, ...
            return tuple(mk("component", whole, k) for k in range(self.m.components(t)))
        if op in ("OpDot", "OpMatrixTimesVector", "OpVectorTimesMatrix", "OpMatrixTimesScalar"):
            return mk(op[2:], *(mk("vec", *x) if isinstance(x, tuple) else x for x in (v(a) for a in args[1:])))
        if op in ("OpIsNan", "OpIsInf", "OpAny", "OpAll", "OpNot", "OpSNegate"):
            return lanes1(lambda a: mk(op[2:], a), v(args[1]))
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
    return v is UNDEF or (isinstance(v, tuple) and all(is_undef(x) for x in v))


def lanes1(fn, a):
    return tuple(fn(p) for p in a) if isinstance(a, tuple) else fn(a)


def insert(x, path, obj):
    if not path:
        return x
    i = path[0]
    return obj[:i] + (insert(x, path[1:], obj[i]),) + obj[i + 1:]


def bin_text(sym, a, b):
    return mk(sym, a, b)


def int_op(op, a, b):
    if isinstance(a, (int, bool)) and isinstance(b, (int, bool)):
        r = INT_BINARY[op](a, b)
        return r & 0xFFFFFFFF if isinstance(r, int) and not isinstance(r, bool) else r
    return mk(INT_SYMBOL.get(op, op), a, b)


def simplify_or(before, cond, r1, r2):
    return mk("or", before, select(cond, r1, r2))


def expressions(spirv_dis, spv, method):
    text = subprocess.run([spirv_dis, "--raw-id", spv], check=True, capture_output=True, text=True).stdout
    m = Module(text)
    ex = Executor(m, method)
    ex.call(m.entry, [], {})
    return [canonical(ex.outputs.get(k, UNDEF)) for k in range(6)], m.fma, len(m.uncontracted)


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
