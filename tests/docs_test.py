#!/usr/bin/python3
"""Docs that cannot rot: README.md, CONTRIBUTING.md and docs/**/*.md checked against the tree.

  docs_test.py links    ROOT                              every relative link and image resolves, anchors too
  docs_test.py snippets ROOT GLSLANG SPIRV_VAL            every ```glsl / ```hlsl block compiles and validates
  docs_test.py wgsl     ROOT [NAGA]                       every ```wgsl block, onb.wgsl prepended, compiles (naga, or wgpu from .venv)
  docs_test.py commands ROOT ONB                          every `onb ...` command line shown runs

A comment line right before a code block marks what it needs (CONTRIBUTING.md#documentation):
<!-- snippet: stage=vert entry=main prepend=shaders/onb.wgsl skip=why -->.
Exit 0 when everything passes, 1 with one line per failure, 77 (ctest's skip) when the wgsl
check has nothing to run with; the reason is printed.
"""
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import unicodedata

# Files a branch not yet merged adds: a link to them passes, with a line saying so, until they
# exist here. Empty: every link is checked.
PENDING = set()
README_MAX_LINES = 300
README_MIN_DOC_PAGES = 6

FENCE = re.compile(r"^(\s*)(`{3,}|~{3,})\s*([\w+-]*)(.*)$")
MARKER = re.compile(r"^\s*<!--\s*snippet:(.*?)-->\s*$")
LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
HTML_REF = re.compile(r"""<(?:img|a)\s[^>]*?(?:src|href)\s*=\s*["']([^"']+)["']""")


def doc_files(root):
    files = [f for f in ("README.md", "CONTRIBUTING.md") if os.path.exists(os.path.join(root, f))]
    for dirpath, dirnames, names in os.walk(os.path.join(root, "docs")):
        dirnames.sort()
        for n in sorted(names):
            if n.endswith(".md"):
                files.append(os.path.relpath(os.path.join(dirpath, n), root))
    return files


def parse(text):
    """Yield ('text', lineno, line) outside code blocks and ('block', lineno, lang, body, marker)."""
    lines = text.split("\n")
    i, marker = 0, None
    while i < len(lines):
        m = FENCE.match(lines[i])
        if m:
            indent, fence, lang = m.group(1), m.group(2), m.group(3).lower()
            start, body = i + 1, []
            i += 1
            while i < len(lines) and not lines[i].strip().startswith(fence):
                body.append(lines[i][len(indent):] if lines[i].startswith(indent) else lines[i].lstrip())
                i += 1
            yield ("block", start, lang, "\n".join(body) + "\n", marker or {})
            marker = None
            i += 1
            continue
        mm = MARKER.match(lines[i])
        if mm:
            marker = parse_marker(mm.group(1))
        elif lines[i].strip():
            marker = None
            yield ("text", i + 1, lines[i])
        i += 1


def parse_marker(s):
    out = {}
    for tok in shlex.split(s):
        k, _, v = tok.partition("=")
        out[k] = v
    return out


def strip_code_spans(line):
    return re.sub(r"(`+)(.+?)\1", " ", line)


# ---------------------------------------------------------------- links

def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    h = re.sub(r"<[^>]+>", "", heading)                      # inline HTML
    h = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", h)         # links keep their text
    h = h.replace("`", "").strip().lower()
    out = []
    for ch in h:
        cat = unicodedata.category(ch)
        if ch in " -_" or cat[0] in "LN" or cat == "Mn":
            out.append("-" if ch == " " else ch)
    return "".join(out)


def anchors(path, cache={}):
    if path not in cache:
        seen, result = {}, set()
        with open(path, encoding="utf-8") as f:
            for kind, _, *rest in parse(f.read()):
                if kind != "text":
                    continue
                m = re.match(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$", rest[0])
                if not m:
                    continue
                s = slug(m.group(2))
                n = seen.get(s, 0)
                seen[s] = n + 1
                result.add(s if n == 0 else f"{s}-{n}")
            # explicit <a name="..."> / id="..." anchors
        with open(path, encoding="utf-8") as f:
            result |= set(re.findall(r"""<a\s+(?:name|id)\s*=\s*["']([^"']+)["']""", f.read()))
        cache[path] = result
    return cache[path]


def check_links(root):
    failures, pending, count = [], set(), 0
    for rel in doc_files(root):
        path = os.path.join(root, rel)
        with open(path, encoding="utf-8") as f:
            items = list(parse(f.read()))
        for kind, lineno, *rest in items:
            if kind != "text":
                continue
            line = strip_code_spans(rest[0])
            for target in LINK.findall(line) + HTML_REF.findall(line):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):     # http:, https:, mailto:
                    continue
                count += 1
                err = resolve(root, rel, target, pending)
                if err:
                    failures.append(f"{rel}:{lineno}: link {target}: {err}")
    for p in sorted(pending):
        print(f"pending: {p} is linked but comes from another branch (issue 21); not checked here")
    failures += front_page(root)
    return failures, f"{count} relative links"


def front_page(root):
    """README.md is a front page (issue 25): short, and it sends the reader to the manual."""
    with open(os.path.join(root, "README.md"), encoding="utf-8") as f:
        text = f.read()
    out = []
    lines = text.count("\n")
    if lines > README_MAX_LINES:
        out.append(f"README.md: {lines} lines; the front page keeps to {README_MAX_LINES} (move detail to docs/)")
    pages = set(re.findall(r"\]\((docs/[\w./-]+\.md)", text))
    if len(pages) < README_MIN_DOC_PAGES:
        out.append(f"README.md: links {len(pages)} pages of docs/, fewer than {README_MIN_DOC_PAGES}")
    return out


def resolve(root, rel, target, pending):
    file_part, _, anchor = target.partition("#")
    if file_part:
        dest = os.path.normpath(os.path.join(os.path.dirname(os.path.join(root, rel)), file_part))
    else:
        dest = os.path.join(root, rel)
    dest_rel = os.path.relpath(dest, root)
    if dest_rel.startswith(".."):
        return "points outside the repository"
    if not os.path.exists(dest):
        if dest_rel in PENDING:
            pending.add(dest_rel)
            return None
        return f"no such file {dest_rel}"
    if anchor:
        if not dest.endswith(".md"):
            return f"anchor #{anchor} into a file that is not markdown"
        if anchor not in anchors(dest):
            return f"no heading with anchor #{anchor} in {dest_rel}"
    return None


# ---------------------------------------------------------------- snippets

def blocks(root, langs):
    for rel in doc_files(root):
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            for kind, lineno, *rest in parse(f.read()):
                if kind == "block" and rest[0] in langs:
                    yield rel, lineno, rest[0], rest[1], rest[2]


GLSL_PRELUDE = '#version 450\n#extension GL_GOOGLE_include_directive : require\n#include "onb.glsl"\n'


def glsl_source(body, stage):
    src = body
    if "#version" not in src:
        src = GLSL_PRELUDE + src
    if not re.search(r"\bvoid\s+main\s*\(", src):
        src += "\nlayout(local_size_x = 1) in;\n" if stage == "comp" else "\n"
        src += "void main() {}\n"
    return src


HLSL_MAINS = {
    "comp": "[numthreads(1, 1, 1)] void {e}() {{}}\n",
    "vert": "float4 {e}() : SV_Position {{ return float4(0, 0, 0, 1); }}\n",
    "frag": "float4 {e}() : SV_Target {{ return float4(0, 0, 0, 1); }}\n",
}


def hlsl_source(body, stage, entry):
    src = body if "#include" in body else '#include "onb.hlsl"\n' + body
    if not re.search(r"\b" + re.escape(entry) + r"\s*\(", src):
        if stage not in HLSL_MAINS:
            return None
        src += "\n" + HLSL_MAINS[stage].format(e=entry)
    return src


def check_snippets(root, glslang, spirv_val):
    failures, count = [], 0
    shaders = os.path.join(root, "shaders")
    with tempfile.TemporaryDirectory() as tmp:
        for rel, lineno, lang, body, marker in blocks(root, ("glsl", "hlsl")):
            where = f"{rel}:{lineno}: {lang} block"
            if "skip" in marker:
                print(f"skipped {where}: {marker['skip']}")
                continue
            if re.search(r"^\s*\.\.\.\s*$", body, re.M):
                failures.append(f"{where}: has a '...' line; write it out or mark it skip=<why>")
                continue
            stage = marker.get("stage", "comp")
            entry = marker.get("entry", "main")
            if lang == "glsl":
                src, env = glsl_source(body, stage), "vulkan1.2"
                cmd = [glslang, "-V", "--target-env", env, "-S", stage, "-I" + shaders]
            else:
                src, env = hlsl_source(body, stage, entry), "vulkan1.1"
                if src is None:
                    failures.append(f"{where}: no entry point '{entry}' and no default for stage {stage}")
                    continue
                cmd = [glslang, "-D", "-V", "--target-env", env, "-S", stage, "-e", entry, "-I" + shaders]
            count += 1
            source = os.path.join(tmp, f"snippet{count}.{lang}")
            spv = source + ".spv"
            with open(source, "w") as f:
                f.write(src)
            r = subprocess.run(cmd + [source, "-o", spv], capture_output=True, text=True)
            if r.returncode == 0:
                r = subprocess.run([spirv_val, "--target-env", env, spv], capture_output=True, text=True)
            if r.returncode != 0:
                msg = " | ".join(l.strip() for l in (r.stdout + r.stderr).splitlines()
                                 if "ERROR" in l or "error" in l)[:400]
                failures.append(f"{where}: does not compile: {msg}")
    return failures, f"{count} glsl/hlsl blocks compiled"


def wgsl_validator(root, naga):
    """The command that compiles one WGSL file: naga-cli if given, else wgpu from .venv."""
    if naga and shutil.which(naga):
        return [naga]
    python = os.path.join(root, ".venv", "bin", "python")
    if os.path.exists(python):
        return [python, os.path.join(root, "tools", "wgsl", "validate.py")]
    return None


def check_wgsl(root, naga):
    found = list(blocks(root, ("wgsl",)))
    if not found:
        return [], "no wgsl blocks"
    validator = wgsl_validator(root, naga)
    if not validator:
        why = f"{len(found)} wgsl block(s) not compiled: neither naga nor .venv with wgpu (tools/bootstrap.sh test makes it)"
        if os.environ.get("ONB_WGSL_REQUIRED") == "1":
            return [why], ""
        print(f"SKIP: {why}")
        return None, ""
    failures, count, skipped = [], 0, 0
    with tempfile.TemporaryDirectory() as tmp:
        for rel, lineno, _, body, marker in found:
            where = f"{rel}:{lineno}: wgsl block"
            if "skip" in marker:
                print(f"skipped {where}: {marker['skip']}")
                continue
            src = ""
            if "prepend" in marker:
                pre = os.path.join(root, marker["prepend"])
                if not os.path.exists(pre):
                    print(f"skipped {where}: {marker['prepend']} does not exist yet (issue 21)")
                    skipped += 1
                    continue
                with open(pre) as f:
                    src = f.read() + "\n"
            elif "onb_" in body:
                failures.append(f"{where}: uses onb_ but has no <!-- snippet: prepend=shaders/onb.wgsl -->")
                continue
            count += 1
            path = os.path.join(tmp, f"snippet{count}.wgsl")
            with open(path, "w") as f:
                f.write(src + body)
            r = subprocess.run(validator + [path], capture_output=True, text=True)
            if r.returncode != 0:
                failures.append(f"{where}: {os.path.basename(validator[-1])}: {(r.stdout + r.stderr).strip()[:400]}")
    if count == 0 and not failures:
        print(f"SKIP: no wgsl block could be compiled ({skipped} waiting for their prepended file)")
        return None, ""
    return failures, f"{count} wgsl blocks validated"


# ---------------------------------------------------------------- commands

PROGRAMS = {"onb", "build/onb", "./build/onb", "build-ci/onb", "bin/onb"}
OUTPUT_FLAGS = {"--json", "--out", "--output", "--map", "--grid", "--markdown"}
# Tiny sizes, so that every shown command runs in seconds: (flag, value) forced or added per subcommand.
TINY = {
    "check": {"--count": "1000"},
    "accuracy": {"--samples": "1000"},
    "disc": {"--side": "32", "--figure2-points": "20"},
    "seams": {"--width": "16", "--height": "9"},
    "bad-inputs": {"--unit-count": "1024"},
    "render": {"--size": "64"},
    "pack-accuracy": {"--samples": "1000"},
}
# Shown, but checked against --help only: a bench too small to time is refused by its own guard
# (physically impossible figures), and a real --quick run is bench_quick's job.
HELP_ONLY = {"bench"}
INPUTS = {
    "frames": "0 0 1\n1 0 0\n0.6 0 -0.8\n",
    "pack": "0 0 1 1 0 0 1\n0 1 0 1 0 0 -1\n",
    "unpack": "0x00000000\n0x12345678\n",
}
PLACEHOLDER = re.compile(r"^([A-Z][A-Z0-9_]*(\.[a-z]+)?|[a-z]|<[^>]*>|\.\.\.|…)$")


def command_lines(root):
    """(where, text) for every onb command line in a shell-ish block or an inline code span."""
    for rel in doc_files(root):
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            items = list(parse(f.read()))
        for kind, lineno, *rest in items:
            if kind == "block":
                if rest[0] not in ("", "sh", "bash", "console", "shell", "text"):
                    continue
                lines = rest[1].splitlines()
                prompted = any(re.match(r"^\s*\$\s", l) for l in lines)
                for k, line in enumerate(lines):
                    if prompted and not re.match(r"^\s*\$\s", line):
                        continue                     # a console block: the rest is output
                    line = re.sub(r"^\s*\$\s+", "", line)
                    line = re.sub(r"\s+#.*$", "", line).strip()
                    for seg in re.split(r"\s*(?:&&|;)\s*", line):
                        if is_onb(seg):
                            yield f"{rel}:{lineno + k}", seg, True
            else:
                for span in re.findall(r"(?<!`)`([^`]+)`(?!`)", rest[0]):
                    if is_onb(span.strip()):
                        yield f"{rel}:{lineno}", span.strip(), False


def is_onb(seg):
    toks = seg.split()
    while toks and re.match(r"^[A-Z_][A-Z0-9_]*=", toks[0]):
        toks = toks[1:]
    return len(toks) >= 2 and toks[0] in PROGRAMS and re.match(r"^(-|[a-zA-Z])", toks[1]) is not None


def split_command(seg):
    toks = seg.replace("…", "...").split()
    env = []
    while re.match(r"^[A-Z_][A-Z0-9_]*=", toks[0]):
        env.append(toks.pop(0))
    return env, toks[1:]


def is_synopsis(env, args):
    text = " ".join(env + args)
    return bool(re.search(r"[\[\]|]|\.\.\.", text)) or any(
        PLACEHOLDER.match(t) for t in args + [e.split("=", 1)[1] for e in env])


def help_text(onb, sub, cache={}):
    if sub not in cache:
        r = subprocess.run([onb] + ([sub] if sub else []) + ["--help"], capture_output=True, text=True)
        cache[sub] = (r.returncode, r.stdout + r.stderr)
    return cache[sub]


def check_synopsis(onb, args):
    sub = args[0] if args and not args[0].startswith("-") else None
    if sub and PLACEHOLDER.match(sub):
        sub = None                                   # `onb COMMAND --help`
    rc, text = help_text(onb, sub)
    if rc != 0:
        return f"`onb {sub or ''} --help` exits {rc}"
    for flag in re.findall(r"(?<![\w-])(--?[a-zA-Z][\w-]*)", " ".join(args)):
        if not re.search(r"(^|[\s,])" + re.escape(flag) + r"(?![\w-])", text, re.M):
            return f"{flag} is not a flag of `onb {sub or ''}`"
    return None


def tiny(args, tmp, inputs):
    """The command with tiny sizes, outputs in tmp/out, inputs (to write) appended to inputs."""
    sub, out = args[0], [args[0]]
    forced = dict(TINY.get(sub, {}))
    if sub == "pack-accuracy" and "--exhaustive" in args:
        forced["--stride"] = "65536"
    i = 1
    while i < len(args):
        a = args[i]
        flag, eq, val = a.partition("=")
        takes = i + 1 < len(args) and not args[i + 1].startswith("--")
        if flag in forced:
            out.append(flag)
            if forced[flag] is not None:
                out.append(forced.pop(flag))
                i += 1 if (eq or not takes) else 2
            else:
                forced.pop(flag)
                i += 1
            continue
        out.append(flag)
        if eq or takes:
            v = val if eq else args[i + 1]
            if flag in OUTPUT_FLAGS:
                v = os.path.join(tmp, "out", os.path.basename(v.rstrip("/")) or "out")
            elif flag == "--input":
                v = os.path.join(tmp, os.path.basename(v))
                inputs.append((sub, v))
            out.append(v)
            i += 1 if eq else 2
        else:
            i += 1
    for flag, v in forced.items():
        out += [flag] if v is None else [flag, v]
    return out


def canonical(args):
    """The subcommand, then its flags with their values, sorted: the same command however ordered."""
    pairs, i = [], 1
    while i < len(args):
        if i + 1 < len(args) and not args[i + 1].startswith("--"):
            pairs.append(args[i] + " " + ("OUT" if args[i] in OUTPUT_FLAGS else args[i + 1]))
            i += 2
        else:
            pairs.append(args[i])
            i += 1
    return args[:1] + sorted(pairs)


def write_gltf_input(sub, path, onb):
    """tests/make_gltf.py's mesh as PATH (.gltf with its buffer embedded, or
    .glb); for `onb unpack`, packed by onb first."""
    import base64
    here = os.path.dirname(os.path.abspath(__file__))
    with tempfile.TemporaryDirectory() as made:
        subprocess.run([sys.executable, os.path.join(here, "make_gltf.py"), made], check=True)
        src = os.path.join(made, "mesh.glb")
        if path.endswith(".gltf"):
            with open(os.path.join(made, "mesh.gltf")) as f:
                asset = json.load(f)
            with open(os.path.join(made, "mesh.bin"), "rb") as f:
                data = base64.b64encode(f.read()).decode()
            asset["buffers"][0]["uri"] = "data:application/octet-stream;base64," + data
            del asset["images"]
            src = os.path.join(made, "embedded.gltf")
            with open(src, "w") as f:
                json.dump(asset, f)
        if sub == "unpack":
            subprocess.run([onb, "pack", "--input", src, "--output", path], check=True, capture_output=True)
        else:
            shutil.copyfile(src, path)


def write_input(sub, path, onb):
    if path.endswith(".gltf") or path.endswith(".glb"):
        write_gltf_input(sub, path, onb)
    elif path.endswith(".npy"):
        import numpy as np
        rows = [[0, 0, 1], [1, 0, 0], [0.6, 0, -0.8]]
        if sub == "pack":  # frames: normal, tangent, w
            rows = [[0, 0, 1, 1, 0, 0, 1], [1, 0, 0, 0, 0, 1, -1], [0.6, 0, -0.8, 0.8, 0, 0.6, 1]]
        np.save(path, np.array(rows, dtype=np.float32))
    else:
        with open(path, "w") as f:
            f.write(INPUTS.get(sub, INPUTS["frames"]))


def check_commands(root, onb):
    failures, ran, synopses, seen = [], 0, 0, {}
    for where, seg, in_block in command_lines(root):
        env, args = split_command(seg)
        # A line in a code block is there to be copied, so it must run as it stands; a span in prose
        # names a command or a few of its flags, so its flags must exist.
        run = in_block and not is_synopsis(env, args) and not (args and args[0] in HELP_ONLY)
        key = ("run " if run else "help ") + " ".join(env + args)
        if key in seen:
            if seen[key]:
                failures.append(f"{where}: `{seg}`: {seen[key]}")
            continue
        if run and args and not args[0].startswith("-"):
            # Lines that differ only in their output paths (or in sizes that tiny() replaces) run once.
            key = "run " + " ".join(env + canonical(tiny(args, "TMP", [])))
            if key in seen:
                continue
        t = time.monotonic()
        if run:
            err = run_tiny(onb, env, args)
            ran += 1
        else:
            err = check_synopsis(onb, args)
            synopses += 1
        if os.environ.get("DOCS_TEST_VERBOSE"):
            print(f"{time.monotonic() - t:6.1f} s  {'run ' if run else 'help'}  {seg}")
        seen[key] = err
        if err:
            failures.append(f"{where}: `{seg}`: {err}")
    return failures, f"{synopses} synopses and prose mentions checked against --help, {ran} command lines run"


def run_tiny(onb, env, args):
    with tempfile.TemporaryDirectory() as tmp:
        os.makedirs(os.path.join(tmp, "out"))
        inputs = []
        try:
            cmd = [onb] + (tiny(args, tmp, inputs) if args and not args[0].startswith("-") else args)
        except (IndexError, ValueError) as e:
            return f"cannot be made tiny: {e}"
        for sub, path in inputs:
            write_input(sub, path, onb)
        e = dict(os.environ)
        e.update(kv.split("=", 1) for kv in env)
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp, env=e, timeout=180)
        except subprocess.TimeoutExpired:
            return f"ran over 180 s as `{' '.join(cmd[1:])}`"
        if r.returncode != 0:
            last = (r.stderr.strip().splitlines() or r.stdout.strip().splitlines() or [""])[-1]
            return f"exits {r.returncode} as `{' '.join(cmd[1:])}`: {last[:300]}"
    return None


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    mode, root = argv[1], argv[2]
    if mode == "links":
        failures, summary = check_links(root)
    elif mode == "snippets":
        failures, summary = check_snippets(root, argv[3], argv[4])
    elif mode == "wgsl":
        failures, summary = check_wgsl(root, argv[3] if len(argv) > 3 else shutil.which("naga"))
        if failures is None:
            return 77
    elif mode == "commands":
        failures, summary = check_commands(root, argv[3])
    else:
        print(f"docs_test.py: unknown mode '{mode}' (links, snippets, wgsl, commands)")
        return 2
    for f in failures:
        print(f)
    print(f"docs_test.py {mode}: {summary}; {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
