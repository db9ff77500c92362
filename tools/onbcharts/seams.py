"""Seam maps on an equirectangular grid, one figure per method: the largest
turn (degrees) between the frame at n and at its neighbours delta away
(layer 0, the measure the table reports; a seam shows only in the cells
within delta of it) and between adjacent grid cells (layer 1, where every
seam shows as a line); all methods' layer 1 in one figure; and the summary
table. From seams.json + seams.npy (`onb seams`)."""
import pathlib

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm

from ._common import label, load_json, load_npy, records


def _draw(ax, turn_rad, step, title):
    deg = np.degrees(turn_rad.astype(np.float64))
    lo = math.degrees(step) / 2  # half the step: a smooth field turns about the step or more
    im = ax.imshow(np.clip(deg, lo, 180.0), cmap="magma", norm=LogNorm(vmin=lo, vmax=180.0), origin="lower",
                   extent=(-180, 180, -90, 90), interpolation="nearest", aspect="auto")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("longitude (deg)")
    ax.set_ylabel("latitude (deg)")
    ax.set_xticks(range(-180, 181, 90))
    ax.set_yticks(range(-90, 91, 45))
    return im


def _table(meta):
    d = math.degrees(meta["delta"])
    lines = [
        f"Seams on {meta['device']}: the largest turn between the frames at n and at its four neighbours "
        f"delta = {meta['delta']:g} rad ({d:.3g} deg) away, {meta['width']} x {meta['height']} grid; "
        f"caps and seam bands of {meta['cap_degrees']:g} deg left out. Turns in degrees. "
        "Smooth-law ratio: largest turn / (delta x the field's largest turn rate) off caps and seams, "
        "<= 1 for a smooth field.",
        "",
        "| method | singular set | largest turn | outside the cap | off the seams | smooth-law ratio "
        "| equator law error | device = CPU |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for m in meta["order"]:
        r = meta["methods"][m]
        eq = f"{math.degrees(r['equator_law_error']):.2g}" if r.get("equator_law_error") is not None else "-"
        agree = "bit for bit" if r["agreement"]["differing"] == 0 else (
            "within tolerance" if r["agreement"]["beyond_tolerance"] == 0 else "**no**")
        lines.append(f"| {m} | {r['singularity'].replace('|', chr(92) + '|')} | {math.degrees(r['max_turn']):.4g} | "
                     f"{math.degrees(r['max_outside_cap']):.4g} | {math.degrees(r['max_off_seams']):.4g} | "
                     f"{r['smooth_law_ratio']:.4f} | {eq} | {agree} |")
    return "\n".join(lines) + "\n"


def render(results_dir, out_dir):
    results_dir, out_dir = pathlib.Path(results_dir), pathlib.Path(out_dir)
    meta = load_json(results_dir / "seams.json")
    maps = load_npy(results_dir / "seams.npy")
    if meta is None or maps is None:
        return []
    recs = records(results_dir)
    order = meta["order"]
    if maps.ndim != 4 or maps.shape[0] != len(order) or maps.shape[1] != 2:
        raise ValueError(f"seams.npy has shape {maps.shape}, expected ({len(order)}, 2, height, width)")
    delta = meta["delta"]
    step = math.radians(180.0 / (meta["height"] - 1))  # latitude spacing of the grid
    written = []
    for i, m in enumerate(order):
        fig, axes = plt.subplots(1, 2, figsize=(13, 3.8), layout="constrained")
        im0 = _draw(axes[0], maps[i][0], delta, f"{label(m, recs)}: to neighbours {delta:g} rad away")
        im1 = _draw(axes[1], maps[i][1], step, f"{label(m, recs)}: to adjacent cells ({math.degrees(step):.2g} deg)")
        fig.colorbar(im0, ax=axes[0], label="turn (deg)")
        fig.colorbar(im1, ax=axes[1], label="turn (deg)")
        path = out_dir / f"seams_{m}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(str(path))
    cols = 2
    rows = math.ceil(len(order) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(12, 3.1 * rows), squeeze=False, layout="constrained")
    for i, m in enumerate(order):
        im = _draw(axes[i // cols][i % cols], maps[i][1], step, label(m, recs))
    for j in range(len(order), rows * cols):
        axes[j // cols][j % cols].axis("off")
    fig.colorbar(im, ax=axes, label="turn (deg)", shrink=0.6)
    fig.suptitle(f"Seam maps on {meta['device']}: largest turn between adjacent cells "
                 f"({math.degrees(step):.2g} deg apart)", fontsize=10)
    path = out_dir / "seams_all.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    written.append(str(path))
    path = out_dir / "seams.md"
    path.write_text(_table(meta))
    written.append(str(path))
    return written
