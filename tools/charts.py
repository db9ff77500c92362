#!/usr/bin/python3
"""Every chart and table of onb's reports, in one folder.

    /usr/bin/python3 tools/charts.py --results docs/results --out docs/charts

Imports each module tools/onbcharts/*.py (names starting with '_' are
helpers) and calls its render(results_dir, out_dir), which returns the files
it wrote; a module whose inputs are missing writes nothing and says so.
Needs Debian's python3-matplotlib (hence /usr/bin/python3). Exit status 1 if
any module failed, 2 for a bad --results folder.
"""
import argparse
import importlib
import pathlib
import sys
import traceback

import matplotlib

matplotlib.use("Agg")  # files only, no display

TOOLS = pathlib.Path(__file__).resolve().parent


def modules():
    for path in sorted((TOOLS / "onbcharts").glob("*.py")):
        if not path.stem.startswith("_"):
            yield path.stem


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", required=True, type=pathlib.Path,
                        help="folder of onb's JSON/npy results (tools/make_results.sh writes docs/results)")
    parser.add_argument("--out", required=True, type=pathlib.Path, help="folder for the PNGs and tables")
    args = parser.parse_args(argv)
    if not args.results.is_dir():
        print(f"charts.py: {args.results}: not a folder of results", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    sys.path.insert(0, str(TOOLS))
    failed = 0
    for name in modules():
        try:
            module = importlib.import_module(f"onbcharts.{name}")
            written = module.render(args.results, args.out) or []
        except Exception:  # one broken chart must not hide the others
            failed += 1
            print(f"charts.py: onbcharts.{name} failed:", file=sys.stderr)
            traceback.print_exc()
            continue
        for f in written:
            print(f)
        if not written:
            # disc.npy and seams.npy are not committed (22 MB): say what makes them.
            print(f"charts.py: onbcharts.{name}: no inputs in {args.results}, nothing written "
                  "(tools/make_results.sh writes them)", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
