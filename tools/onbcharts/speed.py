"""Speed against accuracy for onb: one point per method, x = net ns per frame,
y = RMS and largest error (log), one series per device and per CPU build,
the Pareto front marked; plus the paper-style (Table 1) timing table.

Reads `onb bench` JSON (bench*.json) and `onb accuracy` JSON (accuracy*.json)
from a results folder. tools/charts.py imports every tools/onbcharts module
and calls render(); standalone:

    /usr/bin/python3 tools/onbcharts/speed.py RESULTS_DIR OUT_DIR
"""

import glob
import json
import math
import os
import sys

try:
    from ._common import records
except ImportError:  # run as a script
    from _common import records

CPU_BUILDS = ["g++ scalar", "g++ vec", "clang scalar", "clang vec"]


def _load(pattern):
    out = []
    for path in sorted(glob.glob(pattern)):
        with open(path) as f:
            out.append((path, json.load(f)))
    return out


def machine(b):
    """The machine a bench JSON came from, in words (its "machine" key)."""
    m = b.get("machine")
    if not isinstance(m, dict):
        return "machine not recorded"
    words = [cpu_words(b)]
    if m.get("mesa"):
        words.append("Mesa %s, LLVM %s" % (m["mesa"], m.get("llvm", "?")))
    if m.get("lavapipe_vector_bits"):
        words.append("lavapipe %s-bit" % m["lavapipe_vector_bits"])
    if "load_average_at_start" in m:
        words.append("load average %.1f to %.1f" % (m["load_average_at_start"], m.get("load_average_at_end", -1)))
    return "; ".join(words)


def clocks(b):
    """Which clock timed the sections, e.g. "timestamps" or "alu: wall, others: timestamps"."""
    c = b.get("clocks")
    if not isinstance(c, dict):
        return "timestamps (coverage %.3g)" % b.get("timestamp_coverage", {}).get("median", float("nan"))
    used = sorted(set(c.values()))
    if len(used) == 1:
        return used[0]
    return ", ".join("%s: %s" % (k, v) for k, v in sorted(c.items()))


def _accuracy_for(device, accuracies):
    """The accuracy run of the same device, else the first one: float errors
    are the same bits wherever division is IEEE and nothing is fused."""
    for _, a in accuracies:
        if a.get("device") == device:
            return a
    return accuracies[0][1] if accuracies else None


def _series(benches, accuracies):
    """[(label, [(method, x, rms, max)])]: the device's ALU net cost and each
    CPU build's single-thread loop (ns per frame)."""
    series = []
    for _, b in benches:
        acc = _accuracy_for(b.get("device", ""), accuracies)
        if acc is None:
            continue
        errs = acc.get("methods", {})
        pts = []
        for m, v in b.get("alu", {}).items():
            if isinstance(v, dict) and "net_ns_per_frame" in v and m in errs:
                pts.append((m, v["net_ns_per_frame"], errs[m]["rms"], errs[m]["max"]))
        if pts:
            series.append((b.get("device", "device") + " (ALU net)", pts))
        else:  # `--no-alu` (SwiftShader): the streaming loop's cost per frame
            pts = [(m, v["ns_per_frame"], errs[m]["rms"], errs[m]["max"])
                   for m, v in b.get("streaming", {}).items() if isinstance(v, dict) and m in errs]
            series.append((b.get("device", "device") + " (streaming)", pts))
        for build, c in sorted(b.get("cpu", {}).items()):
            one = c.get("threads", {}).get("1", {}) if isinstance(c, dict) else {}
            pts = [(m, v["ns_per_frame"], errs[m]["rms"], errs[m]["max"])
                   for m, v in one.items() if m in errs]
            if pts:
                series.append(("CPU %s, 1 thread (%s)" % (build, c.get("compiler", "")), pts))
    return series


def pareto(points):
    """Indices of the points no other point beats on both x and y (smaller is
    better), in order of x."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], math.inf
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def _fmt(v):
    return "–" if v is None else ("%.2f" % v if v >= 0.1 else "%.3f" % v)


def _table(benches, accuracies, recs):
    lines = ["# Speed and accuracy (paper Table 1 layout)", ""]
    for path, b in benches:
        acc = _accuracy_for(b.get("device", ""), accuracies)
        errs = acc.get("methods", {}) if acc else {}
        cpu = b.get("cpu", {})
        builds = [k for k in CPU_BUILDS if isinstance(cpu.get(k), dict) and "threads" in cpu[k]]
        all_t = str(b.get("host_threads", ""))
        lines.append("## %s — %s" % (b.get("device", "?"), os.path.relpath(path, os.path.dirname(os.path.dirname(path)))))
        lines.append("")
        lines.append("Machine: %s. Clock: %s." % (machine(b), clocks(b)))
        lines.append("")
        lines.append("Driver: %s. %d normals, %d repetitions, median ns per frame. CPU columns: one thread "
                     "(all %s threads in brackets). Device: streaming through storage buffers (%s layout, "
                     "local size %s) and %s."
                     % (b.get("driver", "?").strip(), b.get("n", 0), b.get("reps", 0), all_t,
                        b.get("streaming", {}).get("layout", "?"), b.get("streaming", {}).get("local_size", "?"),
                        "ALU-bound net cost over the null kernel" if "skipped" not in b.get("alu", {})
                        else "no ALU-bound section (`--no-alu`: its nets are below the device's noise)"))
        if acc:
            lines.append("Errors: footnote-1 metric, %s samples (%s), from %s."
                         % (acc.get("samples", "?"), acc.get("generator", "?"), acc.get("device", "?")))
        lines.append("")
        head = ["method"] + [k for k in builds] + ["device streaming", "device ALU net", "RMS error", "max error"]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "---|" * len(head))
        stream = b.get("streaming", {})
        if "copy" in stream:
            row = ["copy kernel (no math)"] + [""] * len(builds) + [_fmt(stream["copy"]["ns_per_frame"]), "", "", ""]
            lines.append("| " + " | ".join(row) + " |")
        for m in recs:
            row = [m]
            for k in builds:
                t = cpu[k]["threads"]
                one = t.get("1", {}).get(m, {}).get("ns_per_frame")
                many = t.get(all_t, {}).get(m, {}).get("ns_per_frame") if all_t != "1" else None
                row.append(_fmt(one) + (" (%s)" % _fmt(many) if many is not None else ""))
            row.append(_fmt(stream.get(m, {}).get("ns_per_frame")))
            row.append(_fmt(b.get("alu", {}).get(m, {}).get("net_ns_per_frame")))
            e = errs.get(m)
            row += ["%.3g" % e["rms"], "%.3g" % e["max"]] if e else ["–", "–"]
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
    return "\n".join(lines) + "\n"


def _short(label):
    """Panel titles short enough for a fifth of the README's width."""
    label = label.replace(" (ALU net)", "\nALU-bound, net of a null kernel")
    label = label.replace(" (streaming)", "\nstreaming (no ALU net: noise)")
    if label.startswith("CPU "):
        build, _, compiler = label[4:].partition(", 1 thread")
        label = "CPU " + build + ", 1 thread" + ("\n" + compiler.strip(" ()") if compiler.strip(" ()") else "")
    label = label.replace("llvmpipe (LLVM", "lavapipe (LLVM")
    return label.replace("SwiftShader Device (Subzero)", "SwiftShader (Subzero)")


def driver(b):
    """The Vulkan driver a bench JSON ran on, by its --device name ("lavapipe",
    "swiftshader"), else the device's own name."""
    device = b.get("device", "")
    for word, name in (("llvmpipe", "lavapipe"), ("swiftshader", "swiftshader")):
        if word in device.lower():
            return name
    return device or "device"


def cpu_words(b):
    """The machine in words: CPU model, vector ISA and CPU count; the family and model numbers
    where the name has no number (VMs often say only "AMD EPYC", whatever the generation)."""
    m = b.get("machine")
    if not isinstance(m, dict):
        return "machine not recorded"
    name = m.get("cpu_model", "?")
    if not any(c.isdigit() for c in name) and "cpu_family" in m:
        name += " (family %s, model %s)" % (m["cpu_family"], m.get("cpu_model_number", "?"))
    return "%s, %s, %s CPUs" % (name, m.get("isa", "?"), m.get("cores", "?"))


def _run_words(b):
    """The driver and the run's conditions, for a group's caption."""
    m = b.get("machine") if isinstance(b.get("machine"), dict) else {}
    words = [driver(b) + ": " + b.get("driver", b.get("device", "?")).strip()]
    if m.get("lavapipe_vector_bits") and driver(b) == "lavapipe":
        words.append("%s-bit vectors" % m["lavapipe_vector_bits"])
    if "load_average_at_start" in m:
        words.append("load average %.1f to %.1f" % (m["load_average_at_start"], m.get("load_average_at_end", -1)))
    n = b.get("n", 0)
    size = "2^%d" % round(math.log2(n)) if n > 0 and n & (n - 1) == 0 else str(n)
    words.append("%s%s normals; clock: %s" % ("--quick, " if b.get("quick") else "", size, clocks(b)))
    return words


def _loaded(b):
    """Whether other work shared the CPUs (load average above the CPU count)."""
    m = b.get("machine") if isinstance(b.get("machine"), dict) else {}
    cores = m.get("cores") or 1
    return max(m.get("load_average_at_start", 0), m.get("load_average_at_end", 0)) > cores


def panel_groups(results_dir):
    """[(machine words, run words, series, bench JSON)], one per (machine, driver): the
    runs in the machine folders (RESULTS/<slug>/bench*.json, as
    tools/make_results.sh writes them) first, then a top-level bench*.json
    of a (machine, driver) not seen yet (a flat folder such as
    tools/gpu-results.sh's). The first run of each pair is drawn."""
    accuracies = _load(os.path.join(results_dir, "accuracy*.json"))
    runs = _load(os.path.join(results_dir, "*", "bench*.json")) + _load(os.path.join(results_dir, "bench*.json"))
    groups, seen = [], set()
    for _, b in runs:
        m = b.get("machine") if isinstance(b.get("machine"), dict) else {}
        key = (m.get("slug", cpu_words(b)), driver(b))
        if key in seen:
            continue
        series = [(label, [p for p in pts if p[1] > 0]) for label, pts in _series([(None, b)], accuracies)]
        series = [(label, pts) for label, pts in series if pts]
        if series:
            seen.add(key)
            groups.append((cpu_words(b), _run_words(b), series, b))
    return groups


def _panels(fig, series, first, recs):
    """Two rows (RMS, largest error) by one column per series in FIG (a
    subfigure); shared log axes within it; each panel's Pareto front a
    dashed line through ringed points."""
    cols = len(series)
    axes = fig.subplots(2, cols, sharex=True, sharey="row", squeeze=False)
    for row, (key, title) in enumerate(((2, "RMS error"), (3, "largest error"))):
        for col, (label, pts) in enumerate(series):
            ax = axes[row][col]
            for p in pts:
                r = recs.get(p[0], {})  # one colour and marker per method, the same in every panel
                ax.scatter([p[1]], [p[key]], color=r.get("colour", "grey"), marker=r.get("marker", "o"),
                           s=46, zorder=3, label=p[0])
            front = [(pts[i][1], pts[i][key]) for i in pareto([(p[1], p[key]) for p in pts])]
            ax.plot([f[0] for f in front], [f[1] for f in front], color="0.35", lw=1.2, ls="--", zorder=2,
                    marker="o", markersize=13, markerfacecolor="none", markeredgecolor="0.35",
                    label="Pareto front")  # rings: a front of one point shows too
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.grid(True, which="major", alpha=0.35)
            if row == 0:
                ax.set_title(_short(label), fontsize=10)
            if col == 0 and first:
                ax.set_ylabel(title, fontsize=11)
            if row == 1:
                ax.set_xlabel("ns per frame", fontsize=10)
            ax.tick_params(labelsize=9)
    return axes


def _wrap(words, width):
    """Words joined by "; ", broken into lines of at most WIDTH characters."""
    import textwrap
    return "\n".join(textwrap.wrap("; ".join(words), width, break_on_hyphens=False))


def _decade(ax):
    """At least one decade of x, and only the decades labelled: a panel whose
    points span less than that gets ticks that fit."""
    from matplotlib.ticker import LogLocator, NullFormatter
    lo, hi = ax.get_xlim()
    if hi / lo < 10:
        mid = math.sqrt(lo * hi)
        ax.set_xlim(mid / math.sqrt(10) / 1.2, mid * math.sqrt(10) * 1.2)
    ax.xaxis.set_major_locator(LogLocator(base=10))
    ax.xaxis.set_minor_formatter(NullFormatter())


def _small_multiples(plt, groups, recs):
    """One band per machine (captioned with its CPU), in it one group of
    panels per driver (captioned with the driver and the run): each method
    one colour everywhere. No text labels on points: the legend names them."""
    machines = {}  # CPU words -> [(run words, series)], in the groups' order
    for cpu, run, series, _ in groups:
        machines.setdefault(cpu, []).append((_wrap(run, 30 * len(series)), series))
    machines = list(machines.items())
    cols = max(sum(len(s) for _, s in g) for _, g in machines)
    band_h = 6.0
    fig = plt.figure(figsize=(2.55 * cols + 0.9, band_h * len(machines) + 1.2), layout="constrained")
    rows = fig.subfigures(len(machines) + 1, 1, height_ratios=[band_h] * len(machines) + [0.5])
    handles = {}
    for band, (cpu, runs) in zip(rows, machines):
        loaded = any(_loaded(b) for c, _, _, b in groups if c == cpu)
        band.suptitle("Machine: " + cpu + (" (loaded: compare within a panel, not across)" if loaded else ""),
                      fontsize=12, fontweight="bold")
        lines = max(run.count("\n") for run, _ in runs)  # captions padded alike: the panels line up
        widths = [len(s) for _, s in runs] + ([cols - sum(len(s) for _, s in runs)] if
                                              sum(len(s) for _, s in runs) < cols else [])
        subs = band.subfigures(1, len(widths), width_ratios=widths, squeeze=False)[0]
        for i, (run, series) in enumerate(runs):
            subs[i].suptitle("\n" * (lines - run.count("\n")) + run, fontsize=9.5)
            axes = _panels(subs[i], series, i == 0, recs)
            _decade(axes[0][0])  # x is shared within the group
            for ax in axes.flat:
                for h, l in zip(*ax.get_legend_handles_labels()):
                    handles.setdefault(l, h)
    order = [m for m in recs if m in handles] + [l for l in handles if l not in recs]
    rows[-1].legend([handles[l] for l in order], order, loc="center", ncol=len(order), fontsize=11, frameon=False)
    fig.suptitle("Speed against accuracy: lower left is better (device: ALU-bound net cost, or streaming where "
                 "marked; CPU: the GLM loop)",
                 fontsize=12.5)
    return fig


def render(results_dir: str, out_dir: str) -> list[str]:
    """Writes speed_accuracy.png (when accuracy JSON is there) and
    speed_table.md into out_dir; returns their paths."""
    # The table lists every bench file, top-level and per machine folder; the
    # chart draws one group per (machine, driver) (panel_groups).
    benches = _load(os.path.join(results_dir, "bench*.json"))
    per_machine = _load(os.path.join(results_dir, "*", "bench*.json"))
    accuracies = _load(os.path.join(results_dir, "accuracy*.json"))
    if not benches and not per_machine:
        return []
    os.makedirs(out_dir, exist_ok=True)
    written = []

    table = os.path.join(out_dir, "speed_table.md")
    with open(table, "w") as f:
        f.write(_table(benches + per_machine, accuracies, records(results_dir)))
    written.append(table)

    groups = panel_groups(results_dir)
    if not groups:
        return written
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _small_multiples(plt, groups, records(results_dir))
    chart = os.path.join(out_dir, "speed_accuracy.png")
    plt.savefig(chart, dpi=100)
    plt.close("all")
    written.append(chart)
    return written


def main(argv):
    """Standalone: RESULTS is a results folder or one `onb bench` JSON file,
    whatever its name. Exit 1, saying what was looked for, when nothing is
    drawn."""
    if len(argv) != 3:
        sys.exit("usage: speed.py RESULTS_DIR|BENCH_JSON OUT_DIR")
    src, out = argv[1], argv[2]
    if os.path.isfile(src):
        import shutil
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            shutil.copy(src, os.path.join(tmp, "bench.json"))
            # The method records beside the file, else the checkout's (records()).
            beside = os.path.join(os.path.dirname(os.path.abspath(src)), "methods.json")
            if os.path.isfile(beside):
                shutil.copy(beside, os.path.join(tmp, "methods.json"))
            written = render(tmp, out)
    else:
        written = render(src, out)
    if not written:
        sys.exit(f"speed.py: no bench*.json in {src} nor in its subfolders (onb bench --json FILE writes one: "
                 "give that file, or a folder of bench*.json)")
    for p in written:
        print(p)


if __name__ == "__main__":
    main(sys.argv)
