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

# The paper's Table 1 rows first, then ours.
METHODS = ["hughes-moller", "frisvad", "revised", "branchless", "frisvad-max", "stark", "continuous"]
CPU_BUILDS = ["g++ scalar", "g++ vec", "clang scalar", "clang vec"]


def _load(pattern):
    out = []
    for path in sorted(glob.glob(pattern)):
        with open(path) as f:
            out.append((path, json.load(f)))
    return out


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
        series.append((b.get("device", "device") + " (ALU net)", pts))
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


def _table(benches, accuracies):
    lines = ["# Speed and accuracy (paper Table 1 layout)", ""]
    for path, b in benches:
        acc = _accuracy_for(b.get("device", ""), accuracies)
        errs = acc.get("methods", {}) if acc else {}
        cpu = b.get("cpu", {})
        builds = [k for k in CPU_BUILDS if isinstance(cpu.get(k), dict) and "threads" in cpu[k]]
        all_t = str(b.get("host_threads", ""))
        lines.append("## %s — %s" % (b.get("device", "?"), os.path.basename(path)))
        lines.append("")
        lines.append("Driver: %s. %d normals, %d repetitions, median ns per frame. CPU columns: one thread "
                     "(all %s threads in brackets). Device: streaming through storage buffers (%s layout, "
                     "local size %s) and ALU-bound net cost over the null kernel."
                     % (b.get("driver", "?"), b.get("n", 0), b.get("reps", 0), all_t,
                        b.get("streaming", {}).get("layout", "?"), b.get("streaming", {}).get("local_size", "?")))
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
        for m in METHODS:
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


def render(results_dir: str, out_dir: str) -> list[str]:
    """Writes speed_accuracy.png (when accuracy JSON is there) and
    speed_table.md into out_dir; returns their paths."""
    benches = _load(os.path.join(results_dir, "bench*.json"))
    accuracies = _load(os.path.join(results_dir, "accuracy*.json"))
    if not benches:
        return []
    os.makedirs(out_dir, exist_ok=True)
    written = []

    table = os.path.join(out_dir, "speed_table.md")
    with open(table, "w") as f:
        f.write(_table(benches, accuracies))
    written.append(table)

    series = _series(benches, accuracies)
    if not any(pts for _, pts in series):
        return written
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(13, 5.5), sharex=True)
    markers = "os^Dvp*hX<>"
    for col, (ax, key, title) in enumerate(zip(axes, (2, 3), ("RMS error", "largest error"))):
        every = []
        for s, (label, pts) in enumerate(series):
            # Net costs at or below zero are noise; a log axis cannot show them.
            pts = [p for p in pts if p[1] > 0 and p[key] > 0]
            if not pts:
                continue
            dots = ax.scatter([p[1] for p in pts], [p[key] for p in pts], marker=markers[s % len(markers)],
                              label=label if col == 0 else None, s=36)
            # Each series' own front, thin in its colour; the black one is over all.
            own = [(pts[i][1], pts[i][key]) for i in pareto([(p[1], p[key]) for p in pts])]
            ax.step([p[0] for p in own], [p[1] for p in own], where="post", lw=0.6, alpha=0.6,
                    color=dots.get_facecolor()[0])
            for p in pts:
                ax.annotate(p[0], (p[1], p[key]), fontsize=6, xytext=(3, 3), textcoords="offset points")
            every += [(p[1], p[key]) for p in pts]
        if every:
            front = [every[i] for i in pareto(every)]
            ax.step([p[0] for p in front], [p[1] for p in front], where="post", color="k", lw=1, ls="--",
                    label="Pareto front (all series)" if col == 0 else None)
            ax.scatter([p[0] for p in front], [p[1] for p in front], s=140, facecolors="none", edgecolors="k")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("net ns per frame (device: ALU-bound over null kernel; CPU: loop, 1 thread)")
        ax.set_ylabel(title)
        ax.set_title(title + " against speed")
        ax.grid(True, which="both", alpha=0.3)
    fig.legend(loc="lower center", ncol=3, fontsize=7)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    chart = os.path.join(out_dir, "speed_accuracy.png")
    fig.savefig(chart, dpi=120)
    plt.close(fig)
    written.append(chart)
    return written


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: speed.py RESULTS_DIR OUT_DIR")
    for p in render(sys.argv[1], sys.argv[2]):
        print(p)
