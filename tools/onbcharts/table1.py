"""Table 1, measured: RMS and largest footnote-1 error per method from each
accuracy*.json (`onb accuracy`, one file per generator), beside the paper's
values. Writes table1.md and table1.png."""
import pathlib

import matplotlib.pyplot as plt
import numpy as np

from ._common import label, load_json, records

# Duff et al. 2017, Table 1 (1e9 random unit vectors); "copysign" is branchless.
PAPER = {
    "hughes-moller": (3.00e-8, 1.15e-7),
    "frisvad": (3.91e-5, 2.91e-1),
    "revised": (2.13e-8, 1.04e-7),
    "branchless": (2.13e-8, 1.04e-7),
}


def _runs(results_dir):
    runs = []
    for path in sorted(results_dir.glob("accuracy*.json")):
        data = load_json(path)
        if data and "methods" in data:
            runs.append(data)
    return runs


def render(results_dir, out_dir):
    results_dir, out_dir = pathlib.Path(results_dir), pathlib.Path(out_dir)
    runs = _runs(results_dir)
    if not runs:
        return []
    recs = records(results_dir)
    methods = list(PAPER)
    for run in runs:
        methods += [m for m in run["methods"] if m not in methods]
    gens = [r.get("generator", "?") for r in runs]
    lines = [
        "Table 1 measured by `onb accuracy` on " + ", ".join(sorted({r.get("device", "?") for r in runs}))
        + "; " + ", ".join(f"{r.get('generator', '?')}: {r.get('samples', 0):,} samples" for r in runs)
        + ". Paper: Duff et al. 2017, Table 1 (1e9 samples; copysign = branchless). RMS / largest error.",
        "",
        "| method | paper | " + " | ".join(gens) + " |",
        "|---|---|" + "---|" * len(runs),
    ]
    for m in methods:
        paper = PAPER.get(m)
        row = f"| {m} | " + (f"{paper[0]:.2e} / {paper[1]:.2e}" if paper else "-") + " |"
        for run in runs:
            r = run["methods"].get(m)
            row += f" {r['rms']:.2e} / {r['max']:.2e} |" if r else " - |"
        lines.append(row)
    lines += [
        "",
        "Negative determinants, non-finite frames and the input with the largest error:",
        "",
        "| method | " + " | ".join(gens) + " |",
        "|---|" + "---|" * len(runs),
    ]
    for m in methods:
        row = f"| {m} |"
        for run in runs:
            r = run["methods"].get(m)
            if r is None:
                row += " - |"
                continue
            worst = ", ".join(f"{v:.9g}" for v in r.get("worst_input", []))
            row += f" {r['negative_det']} · {r['nonfinite']} · ({worst}) |"
        lines.append(row)
    md = out_dir / "table1.md"
    md.write_text("\n".join(lines) + "\n")

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    width = 0.8 / (1 + len(runs))
    x = np.arange(len(methods))
    for k, (title, idx) in enumerate((("RMS error", 0), ("largest error", 1))):
        ax = axes[k]
        paper_vals = [PAPER[m][idx] if m in PAPER else np.nan for m in methods]
        ax.bar(x, paper_vals, width, label="paper", color="grey")
        for j, run in enumerate(runs):
            key = "rms" if idx == 0 else "max"
            vals = [run["methods"][m][key] if m in run["methods"] else np.nan for m in methods]
            ax.bar(x + (j + 1) * width, vals, width, label=run.get("generator", "?"))
        ax.set_yscale("log")
        ax.set_xticks(x + width * len(runs) / 2)
        ax.set_xticklabels([label(m, recs) for m in methods], rotation=30, ha="right", fontsize=7)
        ax.set_title(title)
        ax.legend(fontsize=7)
    fig.suptitle("Table 1: measured beside the paper", fontsize=10)
    fig.tight_layout()
    png = out_dir / "table1.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return [str(md), str(png)]
