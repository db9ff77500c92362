"""Helpers shared by the chart modules (not a chart: charts.py skips '_' names)."""
import json
import pathlib

import numpy as np
from matplotlib.colors import LinearSegmentedColormap

# The paper's Figure 1 scale on log10(error): blue <= 1e-9, green 1e-7,
# yellow 1e-5, red 1e-3, white >= 1e-1.
FIGURE1_LOG_RANGE = (-9.0, -1.0)
FIGURE1_CMAP = LinearSegmentedColormap.from_list(
    "figure1", [(0.0, "blue"), (0.25, "green"), (0.5, "yellow"), (0.75, "red"), (1.0, "white")])


def load_json(path):
    path = pathlib.Path(path)
    if not path.is_file():
        return None
    with open(path) as f:
        return json.load(f)


def load_npy(path):
    """A float32 .npy as written by onb (numpy.load would do; kept explicit so
    a wrong file fails with a clear message)."""
    path = pathlib.Path(path)
    if not path.is_file():
        return None
    return np.load(path, allow_pickle=False)


def records(results_dir):
    """onb::method_table as `onb methods --json` wrote it to RESULTS/methods.json
    (tools/make_results.sh does): name -> record (label, colour, marker, ...),
    in the charts' order: the paper's Table 1 rows first, then the others by id."""
    path = pathlib.Path(results_dir) / "methods.json"
    data = load_json(path)
    if data is None:
        raise FileNotFoundError(f"{path}: missing (tools/make_results.sh writes it: onb methods --json FILE)")
    rows = sorted(data["methods"], key=lambda r: (r["paper_row"] == 0, r["paper_row"], r["id"]))
    return {r["name"]: r for r in rows}


def label(method, recs):
    return recs[method]["label"] if method in recs else method
