"""The speed-against-accuracy chart from the committed results: a PNG of the
size the README shows readably (small multiples, one group of panels per
machine and driver), not blank, with every method's colour in it; a group
for SwiftShader beside lavapipe's; and a second machine folder (a fixture
made here from the committed run) gives one more band of panels, captioned
with its CPU. Planted: grouping by machine alone (the driver dropped from
the key) fails the SwiftShader check.

Usage: speed_chart_test.py SOURCE_DIR"""

import glob
import json
import os
import shutil
import struct
import sys
import tempfile

sys.path.insert(0, os.path.join(sys.argv[1], "tools"))
from onbcharts import speed  # noqa: E402
from onbcharts._common import records  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.image as image  # noqa: E402
import numpy as np  # noqa: E402

RESULTS = os.path.join(sys.argv[1], "docs", "results")


def draw(results, out):
    """(width, height, pixels) of the chart drawn from RESULTS."""
    written = speed.render(results, out)
    png = os.path.join(out, "speed_accuracy.png")
    assert png in written, written
    with open(png, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    width, height = struct.unpack(">II", head[16:24])
    return width, height, image.imread(png)[:, :, :3]


def drivers(groups, cpu):
    """The drivers of the groups on the machine CPU, from their captions."""
    return [run[0].split(":")[0] for c, run, _, _ in groups if c == cpu]


def benched(folder):
    """The methods of the record that some bench run in FOLDER timed (a run
    made before a method existed lacks it)."""
    runs = glob.glob(os.path.join(folder, "*", "bench*.json")) + glob.glob(os.path.join(folder, "bench*.json"))
    timed = set()
    for path in runs:
        with open(path) as f:
            timed |= set(json.load(f).get("streaming", {}))
    return [m for m in records(RESULTS) if m in timed]


with tempfile.TemporaryDirectory() as tmp:
    width, height, pixels = draw(RESULTS, os.path.join(tmp, "committed"))
    # Wide enough for one panel per series at a readable size, not a poster:
    # one band of at most 600 px (plus title and legend) per machine folder.
    bands = len({cpu for cpu, *_ in speed.panel_groups(RESULTS)})
    assert 900 <= width <= 2400 and 400 * bands <= height <= 600 * bands + 200, (width, height, bands)
    ink = (pixels < 0.9).any(axis=2).mean()
    assert 0.02 < ink < 0.6, "blank or solid: %.3f of the pixels are not white" % ink
    assert len(benched(RESULTS)) >= 7, benched(RESULTS)
    for method, colour in ((m, records(RESULTS)[m]["colour"]) for m in benched(RESULTS)):
        rgb = np.array([int(colour[i:i + 2], 16) / 255 for i in (1, 3, 5)])
        near = (np.abs(pixels - rgb) < 0.02).all(axis=2).sum()
        assert near >= 20, "%s's colour %s is missing (%d pixels)" % (method, colour, near)

    # A SwiftShader run beside lavapipe's on one machine: two groups, each
    # captioned with the CPU (model, ISA, cores) and its driver. The
    # committed one where it exists; else a fixture made here from the
    # committed lavapipe run (its device renamed, its CPU loops dropped, as
    # make_results.sh's --no-cpu run), since on a loaded machine the bench
    # may refuse SwiftShader's ALU nets as noise (docs/bench.md).
    lavapipe_run = sorted(glob.glob(os.path.join(RESULTS, "*", "bench-lavapipe.json")))[0]
    with open(lavapipe_run) as f:
        cpu = speed.cpu_words(json.load(f))
    assert "CPUs" in cpu and "?" not in cpu, cpu
    assert drivers(speed.panel_groups(RESULTS), cpu)[0] == "lavapipe", speed.panel_groups(RESULTS)
    both = os.path.join(tmp, "with-swiftshader")
    shutil.copytree(RESULTS, both)
    planted = os.path.join(both, os.path.basename(os.path.dirname(lavapipe_run)), "bench-swiftshader.json")
    if not os.path.exists(planted):
        with open(lavapipe_run) as f:
            ss = json.load(f)
        ss.update(device="SwiftShader Device (Subzero)", driver="SwiftShader driver (test fixture)", cpu={})
        with open(planted, "w") as f:
            json.dump(ss, f)
    groups = speed.panel_groups(both)
    assert sorted(drivers(groups, cpu)) == ["lavapipe", "swiftshader"], [(c, r[0]) for c, r, _, _ in groups]
    ss_group = [g for g in groups if g[1][0].startswith("swiftshader")][0]
    # Its one panel: the ALU nets, or for a `--no-alu` run (make_results.sh's
    # default there: SwiftShader's nets are below its noise) the streaming
    # costs, marked as such; every method either way.
    with open(planted) as f:
        ss_run = json.load(f)
    kind = "(streaming)" if "skipped" in ss_run.get("alu", {}) else "(ALU net)"
    assert [label for label, _ in ss_group[2]] == ["SwiftShader Device (Subzero) " + kind], ss_group[2]
    want = sorted(m for m in records(RESULTS) if m in ss_run.get("streaming", {}))
    assert sorted(m for m, *_ in ss_group[2][0][1]) == want, (ss_group[2][0][1], want)

    # Without the SwiftShader runs their groups (one panel wide) are gone
    # (every machine's: the chart is as wide as its widest band).
    bare = os.path.join(tmp, "no-swiftshader")
    shutil.copytree(both, bare)
    for run in glob.glob(os.path.join(bare, "*", "bench-swiftshader.json")):
        os.remove(run)
    assert drivers(speed.panel_groups(bare), cpu) == ["lavapipe"], drivers(speed.panel_groups(bare), cpu)
    w_ss, h_ss, _ = draw(both, os.path.join(tmp, "both-out"))
    committed_has_ss = "swiftshader" in drivers(speed.panel_groups(RESULTS), cpu)
    w_bare = draw(bare, os.path.join(tmp, "bare-out"))[0] if committed_has_ss else width
    assert w_bare < w_ss <= 2400, ("the SwiftShader group adds no column", w_bare, w_ss)

    # A second machine folder: a second band, captioned with that machine.
    two = os.path.join(tmp, "two-machines")
    shutil.copytree(RESULTS, two)
    with open(lavapipe_run) as f:
        other = json.load(f)
    other["machine"].update(cpu_model="AMD EPYC 7B13 (test fixture)", isa="AVX2", cores=2,
                            slug="amd-epyc-7b13-avx2-2cpu-fixture")
    os.makedirs(os.path.join(two, "amd-epyc-7b13-avx2-2cpu-fixture"))
    with open(os.path.join(two, "amd-epyc-7b13-avx2-2cpu-fixture", "bench-lavapipe.json"), "w") as f:
        json.dump(other, f)
    groups2 = speed.panel_groups(two)
    assert len(groups2) == len(speed.panel_groups(RESULTS)) + 1, (len(groups2), len(speed.panel_groups(RESULTS)))
    assert drivers(groups2, "AMD EPYC 7B13 (test fixture), AVX2, 2 CPUs") == ["lavapipe"], \
        [(c, r[0]) for c, r, _, _ in groups2]
    w_two, h_two, _ = draw(two, os.path.join(tmp, "two-out"))
    assert h_two > 0.9 * height * (bands + 1) / bands, ("no band for the added machine", h_two, height, bands)
print("speed chart: %dx%d, %.1f%% ink, every method's colour present; a SwiftShader run adds a group "
      "(%d -> %d px wide); a second machine adds a band (%d -> %d px high)"
      % (width, height, 100 * ink, w_bare, w_ss, height, h_two))
