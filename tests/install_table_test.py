#!/usr/bin/env python3
"""docs/build.md's table of installed files against what `cmake --install`
wrote: every path the table names (in backticks, under the prefix) is a file
of the installed tree, and every installed file is in the table.

Usage: install_table_test.py REPO PREFIX
"""
import pathlib
import re
import sys


def table_paths(build_md):
    text = build_md.read_text(encoding="utf-8")
    start = text.index("| what | where (under the prefix) |")
    rows = text[start:].split("\n\n", 1)[0].splitlines()[2:]
    paths = set()
    for row in rows:
        where = row.split("|")[2]
        paths.update(p for p in re.findall(r"`([^`]+)`", where) if "/" in p)
    return paths


def main(repo, prefix):
    prefix = pathlib.Path(prefix)
    installed = {str(p.relative_to(prefix)) for p in prefix.rglob("*") if p.is_file()}
    named = table_paths(pathlib.Path(repo) / "docs" / "build.md")
    failed = 0
    for p in sorted(installed - named):
        print(f"FAIL: {p} is installed but docs/build.md's table does not name it")
        failed += 1
    for p in sorted(named - installed):
        print(f"FAIL: docs/build.md's table names {p}, which cmake --install did not write")
        failed += 1
    print(f"install_table: {len(named)} paths named, {len(installed)} installed; "
          f"{len(installed & named)} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
