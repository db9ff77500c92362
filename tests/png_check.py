#!/usr/bin/env python3
"""A chart is a real picture: a PNG of at least the given size whose plotted
data shows. Axes, ticks, labels and the background are grey (r = g = b up to
antialiasing); the data is drawn in colour (colormaps, the line and bar
colours), so the share of chromatic pixels tells a chart with data from a
blank or axes-only one.

Usage: png_check.py --min-size WxH --min-chromatic FRACTION FILE...
Prints one line per failing file and exits 1 if any fails.
"""
import argparse
import sys

import matplotlib.image as mpimg
import numpy as np

# A pixel is chromatic when its channels spread by more than this (of 255):
# antialiased grey text stays below it.
CHROMA = 24


def check(path, min_w, min_h, min_chromatic):
    with open(path, "rb") as f:
        if f.read(8) != b"\x89PNG\r\n\x1a\n":
            return "not a PNG"
    a = mpimg.imread(path)
    if a.ndim != 3 or a.shape[2] < 3:
        return "not an RGB image (shape %r)" % (a.shape,)
    h, w = a.shape[:2]
    if w < min_w or h < min_h:
        return "%dx%d, smaller than %dx%d" % (w, h, min_w, min_h)
    rgb = (a[..., :3] * 255).round().astype(np.int32).reshape(-1, 3)
    colours = len(np.unique(rgb, axis=0))
    if colours <= 2:
        return "%d colours: blank" % colours
    chroma = rgb.max(axis=1) - rgb.min(axis=1)
    share = float((chroma > CHROMA).mean())
    if share < min_chromatic:
        return "%.4f of its pixels in colour, expected at least %.4f (no data drawn?)" % (share, min_chromatic)
    return None


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--min-size", default="200x150")
    p.add_argument("--min-chromatic", type=float, default=0.002)
    p.add_argument("files", nargs="+")
    a = p.parse_args()
    min_w, min_h = (int(v) for v in a.min_size.split("x"))
    failed = 0
    for f in a.files:
        try:
            why = check(f, min_w, min_h, a.min_chromatic)
        except (OSError, ValueError, SyntaxError) as e:
            why = "unreadable (%s)" % e
        if why:
            failed += 1
            print("%s: %s" % (f, why))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
