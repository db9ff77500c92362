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


# The records of this checkout, which the test methods_doc keeps equal to
# `onb methods --json`: for a results folder without its own.
CHECKOUT_RECORDS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "results" / "methods.json"


def records(results_dir):
    """onb::method_table as `onb methods --json` wrote it to RESULTS/methods.json
    (tools/make_results.sh does), else this checkout's: name -> record (label,
    colour, marker, ...), in the charts' order: the paper's Table 1 rows
    first, then the others by id."""
    path = pathlib.Path(results_dir) / "methods.json"
    data = load_json(path if path.is_file() else CHECKOUT_RECORDS)
    if data is None:
        raise FileNotFoundError(f"{path}: missing, and so is {CHECKOUT_RECORDS} (onb methods --json FILE writes it)")
    rows = sorted(data["methods"], key=lambda r: (r["paper_row"] == 0, r["paper_row"], r["id"]))
    return {r["name"]: r for r in rows}


def label(method, recs):
    return recs[method]["label"] if method in recs else method
