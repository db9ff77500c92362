"""Figure 1: per-method heatmaps of the footnote-1 error over the disc
(x, y, -sqrt(1 - x^2 - y^2)), from disc.json + disc.npy (`onb disc`)."""
import pathlib

import math

import matplotlib.pyplot as plt
import numpy as np

from ._common import FIGURE1_CMAP, FIGURE1_LOG_RANGE, label, load_json, records, load_npy


def _log_error(grid):
    with np.errstate(divide="ignore", invalid="ignore"):
        lg = np.log10(grid.astype(np.float64))
    # Exact frames (error 0) are below the scale: blue. Non-finite frames
    # (+inf) are above it: white. NaN is outside the disc.
    lg[grid == 0] = FIGURE1_LOG_RANGE[0]
    return np.ma.masked_invalid(np.where(np.isinf(grid), FIGURE1_LOG_RANGE[1], lg))


def _draw(ax, grid, title):
    cmap = FIGURE1_CMAP.copy()
    cmap.set_bad("#dddddd")
    im = ax.imshow(_log_error(grid), cmap=cmap, vmin=FIGURE1_LOG_RANGE[0], vmax=FIGURE1_LOG_RANGE[1],
                   extent=(-1, 1, -1, 1), interpolation="nearest")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("n.x")
    ax.set_ylabel("n.y")
    ax.set_aspect("equal")
    return im


def _colorbar(fig, im, ax):
    bar = fig.colorbar(im, ax=ax, shrink=0.8)
    bar.set_ticks(range(-9, 0, 2))
    bar.set_ticklabels([f"1e{t}" for t in range(-9, 0, 2)])
    bar.set_label("RMS deviation (footnote 1)")


def render(results_dir, out_dir):
    results_dir, out_dir = pathlib.Path(results_dir), pathlib.Path(out_dir)
    meta = load_json(results_dir / "disc.json")
    grids = load_npy(results_dir / "disc.npy")
    if meta is None or grids is None:
        return []
    recs = records(results_dir)
    order = meta["order"]
    if grids.shape[0] != len(order):
        raise ValueError(f"disc.npy has {grids.shape[0]} methods, disc.json lists {len(order)}")
    written = []
    for i, method in enumerate(order):
        stats = meta["methods"][method]
        fig, ax = plt.subplots(figsize=(5, 4.2))
        im = _draw(ax, grids[i], f"{label(method, recs)}\nRMS {stats['rms']:.2e}, max {stats['max']:.2e}")
        _colorbar(fig, im, ax)
        fig.tight_layout()
        path = out_dir / f"disc_{method}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(str(path))
    cols = min(4, len(order))
    rows = math.ceil(len(order) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.3 * cols + 1, 3.2 * rows), squeeze=False, layout="constrained")
    for i, method in enumerate(order):
        im = _draw(axes[i // cols][i % cols], grids[i], label(method, recs))
    for j in range(len(order), rows * cols):
        axes[j // cols][j % cols].axis("off")
    _colorbar(fig, im, axes)
    fig.suptitle(f"Figure 1 on {meta['device']}: footnote-1 error, z = -sqrt(1 - x² - y²), "
                 f"{meta['side']}² grid", fontsize=10)
    path = out_dir / "disc_all.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    written.append(str(path))
    return written
