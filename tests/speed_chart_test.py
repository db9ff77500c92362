"""The speed-against-accuracy chart from the committed results: a PNG of the
size the README shows readably (small multiples, one column per device or
CPU build), not blank, with every method's colour in it.

Usage: speed_chart_test.py SOURCE_DIR"""

import os
import struct
import sys
import tempfile

sys.path.insert(0, os.path.join(sys.argv[1], "tools"))
from onbcharts import speed  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.image as image  # noqa: E402
import numpy as np  # noqa: E402

with tempfile.TemporaryDirectory() as out:
    written = speed.render(os.path.join(sys.argv[1], "docs", "results"), out)
    png = os.path.join(out, "speed_accuracy.png")
    assert png in written, written
    with open(png, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    width, height = struct.unpack(">II", head[16:24])
    # Wide enough for one panel per series at a readable size, not a poster.
    assert 900 <= width <= 2400 and 400 <= height <= 1200, (width, height)
    pixels = image.imread(png)[:, :, :3]
    ink = (pixels < 0.9).any(axis=2).mean()
    assert 0.02 < ink < 0.6, "blank or solid: %.3f of the pixels are not white" % ink
    for method, colour in speed.COLOURS.items():
        rgb = np.array([int(colour[i:i + 2], 16) / 255 for i in (1, 3, 5)])
        near = (np.abs(pixels - rgb) < 0.02).all(axis=2).sum()
        assert near >= 20, "%s's colour %s is missing (%d pixels)" % (method, colour, near)
print("speed chart: %dx%d, %.1f%% ink, every method's colour present" % (width, height, 100 * ink))
