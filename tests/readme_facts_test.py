#!/usr/bin/env python3
"""Facts in README.md, CONTRIBUTING.md and docs/*.md that a newcomer checked against the program (issue 26).

(That every shader block compiles as pasted is docs_test.py's `snippets`.)
- each synopsis line marks a flag required (no brackets) exactly when
  `onb COMMAND --help` says REQUIRED;
- the package list names every package tools/bootstrap.sh installs;
- a bad-input NaN count stated in the docs is the committed run's
  (docs/results/bad-inputs.json);
- paper_variants is said to print the methods tools/paper_variants.cpp has;
- no `onb render` command shown writes into the tree;
- docs/stability.md's disc table (RMS and max per method) is the committed
  run's (docs/results/disc.json), to the digits it prints;
- the README's per-driver table gives the committed runs' figures
  (docs/results/<machine>/bench-<driver>.json, as docs/charts/drivers.md).

Usage: readme_facts_test.py <repo> <onb>
"""
import json
import pathlib
import re
import subprocess
import sys
import tempfile

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def code_blocks(readme, lang):
    """The blocks fenced with ```LANG (LANG "" for bare fences)."""
    blocks, current, fence = [], None, None
    for line in readme.splitlines(True):
        if current is None and line.startswith("```"):
            fence, current = line[3:].strip(), []
        elif current is not None and line.startswith("```"):
            if fence == lang:
                blocks.append("".join(current))
            current = None
        elif current is not None:
            current.append(line)
    return blocks


def synopsis_lines(readme):
    """(command, text) of each `onb COMMAND [flags]` line in code blocks, continuations joined."""
    lines = []
    for block in code_blocks(readme, ""):
        for line in block.splitlines():
            m = re.match(r"onb ([a-z-]+)\s+(.*)", line)
            if m and "--" in m.group(2) and "|" not in m.group(2).split("--")[0]:
                lines.append([m.group(1), m.group(2)])
            elif lines and re.match(r"\s{8,}\[", line):
                lines[-1][1] += " " + line.strip()
    return lines


def required_in_synopsis(text):
    text = text.split("#")[0]
    depth, required, flags = 0, set(), set()
    for token in re.findall(r"\[|\]|--[a-z0-9-]+", text):
        if token == "[":
            depth += 1
        elif token == "]":
            depth -= 1
        else:
            flags.add(token)
            if depth == 0:
                required.add(token)
    return flags, required


def synopsis_matches_help(readme, onb):
    lines = synopsis_lines(readme)
    check(any(c == "frames" for c, _ in lines), "no synopsis line for onb frames")
    for command, text in lines:
        flags, required = required_in_synopsis(text)
        help_text = subprocess.run([onb, command, "--help"], capture_output=True, text=True).stdout
        help_required = set(re.findall(r"^\s*(--[a-z0-9-]+)\b[^\n]*\bREQUIRED\b", help_text, re.M))
        check(required <= help_required,
              f"synopsis of onb {command} marks {sorted(required - help_required)} required; --help does not")
        check(help_required <= required,
              f"synopsis of onb {command} shows {sorted(help_required - required)} as optional; --help requires it")


# README's words for packages whose Debian names it does not spell out.
PROSE = {"libcli11-dev": "CLI11", "nlohmann-json3-dev": "nlohmann-json", "python3": None}


def package_list_complete(repo, readme):
    bootstrap = (repo / "tools/bootstrap.sh").read_text()
    packages = re.search(r"packages=\((.*?)\)", bootstrap, re.S).group(1).split()
    start = readme.index("`bootstrap.sh` installs only Debian packages")  # CONTRIBUTING.md
    listed = readme[start:readme.index("Nothing is downloaded", start)]
    for p in packages:
        word = PROSE.get(p, p)
        if word is None:
            continue
        check(re.search(r"(?<![\w-])" + re.escape(word) + r"(?![\w-])", listed),
              f"README's package list lacks {p} (tools/bootstrap.sh installs it)")


def nan_count_is_the_runs(repo, readme):
    rows = json.loads((repo / "docs/results/bad-inputs.json").read_text())["rows"]
    measured = sum(r["nan_payload_only"] for r in rows)
    for n in re.findall(r"sign bits of (\d+) NaNs", readme):
        check(int(n) == measured, f"the docs' NaN count {n} is not the committed run's {measured}")
    doc = (repo / "docs/bad-inputs.md").read_text()
    for n in re.findall(r"(\d+) NaN components differ", doc):
        check(int(n) == measured, f"docs/bad-inputs.md's NaN count {n} is not the committed run's {measured}")


def paper_variants_described(repo, readme):
    source = (repo / "tools/paper_variants.cpp").read_text()
    table = re.search(r"const Variant variants\[\] = \{(.*?)\};", source, re.S).group(1)
    methods = sorted({n for n in re.findall(r'\{"([a-z-]+)(?:, fma)?"', table)})
    start = readme.index("`build/paper_variants 1e7`")
    sentence = readme[start:readme.index("\n\n", start)]  # its paragraph
    names = {"hughes-moller": "Hughes–Möller", "frisvad": "Frisvad", "branchless": "branchless"}
    for method in methods:
        check(names.get(method, method) in sentence, f"README's paper_variants line does not name {method}")
    check("every method" not in sentence, f"README says paper_variants prints every method; it prints {methods}")


def render_writes_outside(repo, readme):
    shown = [l for b in code_blocks(readme, "") + code_blocks(readme, "sh") for l in b.splitlines()
             if re.match(r"\s*build/onb render\b", l)]
    check(shown, "no `build/onb render` command in README")
    for line in shown:
        for flag, path in re.findall(r"(--out|--json)\s+(\S+)", line):
            check(path.startswith("/"), f"README's `{line.strip()}` writes {flag} {path} into the tree")


def sig3(x):
    return f"{x:.2e}".replace("e-0", "e-")


def disc_table_is_the_runs(repo):
    methods = json.loads((repo / "docs/results/disc.json").read_text())["methods"]
    doc = (repo / "docs/stability.md").read_text()
    start = doc.index("## 1. Precision over the Figure 1 disc")
    doc = doc[start:doc.index("\n## ", start + 1)]
    rows = re.findall(r"^\| ([a-z, -]+) \| ([0-9.e-]+) \| ([0-9.e-]+)", doc, re.M)
    check(rows, "docs/stability.md has no disc table")
    seen = set()
    for names, rms, worst in rows:
        for name in names.split(", "):
            m = methods.get(name)
            check(m is not None, f"docs/stability.md's disc table names {name}, not in disc.json")
            if m:
                seen.add(name)
                check((rms, worst) == (sig3(m["rms"]), sig3(m["max"])),
                      f"docs/stability.md's disc row {name}: {rms} {worst}, disc.json: {sig3(m['rms'])} {sig3(m['max'])}")
    check(seen == set(methods), f"docs/stability.md's disc table lacks {sorted(set(methods) - seen)}")


def driver_table_is_the_runs(repo, readme_md):
    """README's per-driver table: each row's figures are the committed run's of
    its driver on the machine its caption names (docs/results/<machine>/),
    as tools/onbcharts/drivers.py formats them (docs/charts/drivers.md)."""
    sys.path.insert(0, str(repo / "tools"))
    from onbcharts import drivers
    start = readme_md.find("| driver (`--device`) |")
    check(start >= 0, "README has no per-driver table")
    if start < 0:
        return
    block = readme_md[start:readme_md.find("\n\n", readme_md.find("\n\n", start) + 2)]
    m = re.search(r"docs/results/([a-z0-9-]+)/", block)
    check(m, "the per-driver table's caption names no docs/results/<machine>/ folder")
    if not m:
        return
    runs = dict(drivers.machines(repo / "docs" / "results").get(m.group(1), []))
    check("docs/charts/drivers.md" in block, "the per-driver table does not point to docs/charts/drivers.md")
    rows = re.findall(r"^\| `([a-z]+)`[^|]*\|[^|]*\| ([^|]*) \| ([^|]*) \|$", block, re.M)
    check(runs and set(runs) <= {name for name, _, _ in rows},
          f"docs/results/{m.group(1)}/ has runs of {sorted(runs)}; README's per-driver table rows: "
          f"{[name for name, _, _ in rows]}")
    for name, stream, frag in rows:
        f = drivers.figures(runs.get(name, {}))  # a driver without a run: dashes
        want = (f"{f['streaming']}, {f['continuous_vs_branchless']}",
                f"{f['fragment_branchless']}, {f['fragment_continuous']}")
        check((stream.strip(), frag.strip()) == want,
              f"README's {name} row says {stream.strip()} | {frag.strip()}; docs/results/{m.group(1)}/ "
              f"gives {want[0]} | {want[1]}")


def main():
    repo, onb = pathlib.Path(sys.argv[1]), sys.argv[2]
    pages = [repo / "README.md", repo / "CONTRIBUTING.md"] + sorted((repo / "docs").glob("*.md"))
    readme = "\n".join(p.read_text() for p in pages)
    synopsis_matches_help(readme, onb)
    package_list_complete(repo, readme)
    nan_count_is_the_runs(repo, readme)
    paper_variants_described(repo, readme)
    render_writes_outside(repo, readme)
    disc_table_is_the_runs(repo)
    driver_table_is_the_runs(repo, (repo / "README.md").read_text())
    for f in failures:
        print("FAIL:", f)
    print(f"readme_facts: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
