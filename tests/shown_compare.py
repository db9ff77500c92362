#!/usr/bin/env python3
"""Compares what two files show, not their bytes: a chart or table drawn on
this machine against the one committed, which another CPU drew.

numpy and matplotlib pick SIMD code paths by CPU, so the last bits of a
drawn coordinate or a printed figure move between machines. What a reader
sees does not. The rules (CONTRIBUTING.md, "Comparing generated files"):

- PNG: the same size; every pixel of each image has, within PIXEL_REACH
  pixels of the same place in the other image, one whose channels are all
  within LEVEL_TOLERANCE of its own. Antialiasing that moves by a fraction
  of a pixel passes; a point moved by more than a pixel, a changed label or
  a missing series does not.
- Text (.md, .txt, .json): the same text once every number is taken out;
  numbers agree to one unit in the last digit printed (the coarser of the
  two), since a value on a rounding boundary may print either way.

Usage: shown_compare.py DRAWN COMMITTED
Prints one line saying what differs and exits 1, or exits 0 silently.
"""
import re
import sys
from decimal import Decimal, InvalidOperation

import matplotlib.image as mpimg
import numpy as np

# Of 255: antialiased edges that moved by a fraction of a pixel change by a
# few levels; a data pixel against the background changes by far more.
LEVEL_TOLERANCE = 24
PIXEL_REACH = 1

NUMBER = re.compile(r"[-+]?(?:\d[\d,]*\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _levels(path):
    a = mpimg.imread(path)
    if a.ndim == 2:
        a = a[..., None]
    if a.dtype != np.uint8:
        a = np.round(a * 255)
    return a[..., :3].astype(np.int16)


def _unmatched(a, b):
    """Pixels of a with no pixel of b within PIXEL_REACH that matches them."""
    h, w = a.shape[:2]
    r = PIXEL_REACH
    padded = np.pad(b, ((r, r), (r, r), (0, 0)), mode="edge")
    matched = np.zeros((h, w), dtype=bool)
    for dy in range(2 * r + 1):
        for dx in range(2 * r + 1):
            shifted = padded[dy:dy + h, dx:dx + w]
            matched |= np.abs(a - shifted).max(axis=2) <= LEVEL_TOLERANCE
    return np.argwhere(~matched)


def compare_png(drawn, committed):
    a, b = _levels(drawn), _levels(committed)
    if a.shape != b.shape:
        return "size %dx%d, committed %dx%d" % (a.shape[1], a.shape[0], b.shape[1], b.shape[0])
    for name, (x, y) in (("drawn", (a, b)), ("committed", (b, a))):
        bad = _unmatched(x, y)
        if len(bad):
            row, col = bad[0]
            return "%d %s pixels have no match within %d px and %d levels (first at x=%d, y=%d)" % (
                len(bad), name, PIXEL_REACH, LEVEL_TOLERANCE, col, row)
    return None


def _last_digit_unit(token):
    """One unit in the last printed digit of a number token, as a Decimal."""
    mantissa, _, exponent = token.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return Decimal(1).scaleb(-decimals + int(exponent or 0))


def _number(token):
    try:
        return Decimal(token.replace(",", ""))
    except InvalidOperation:
        return None


def compare_text(drawn, committed):
    with open(drawn, encoding="utf-8") as f:
        a = f.read()
    with open(committed, encoding="utf-8") as f:
        b = f.read()
    if NUMBER.sub("#", a) != NUMBER.sub("#", b):
        for i, (la, lb) in enumerate(zip(NUMBER.sub("#", a).splitlines(), NUMBER.sub("#", b).splitlines())):
            if la != lb:
                return "line %d's text differs: %r, committed %r" % (i + 1, la[:80], lb[:80])
        return "the text differs (lines added or removed)"
    for ta, tb in zip(NUMBER.findall(a), NUMBER.findall(b)):
        if ta == tb:
            continue
        va, vb = _number(ta), _number(tb)
        unit = max(_last_digit_unit(ta), _last_digit_unit(tb))
        if va is None or vb is None or abs(va - vb) > unit:
            return "figure %s, committed %s (more than one unit in the last digit)" % (ta, tb)
    return None


def compare(drawn, committed):
    with open(committed, "rb") as f:
        png = f.read(8) == b"\x89PNG\r\n\x1a\n"
    return compare_png(drawn, committed) if png else compare_text(drawn, committed)


def main(argv):
    if len(argv) != 3:
        print(next(l for l in __doc__.splitlines() if l.startswith("Usage:")), file=sys.stderr)
        return 2
    why = compare(argv[1], argv[2])
    if why:
        print("%s: %s" % (argv[2], why))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
