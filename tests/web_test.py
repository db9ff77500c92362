#!/usr/bin/env python3
"""web/index.html in headless Chromium (WebGPU on SwiftShader), the way a
user opens it: served from a loopback port, the repository's web/ and
shaders/ only. Waits for the page's console line starting with PREFIX and
checks it.

Usage: web_test.py ROOT QUERY PREFIX EXPECTED [--also PREFIX]... [--timeout S]
  e.g. web_test.py . "check" "onb check: " "onb check: pass"
--also: a line with this prefix must have come too (before or with PREFIX's).
Prints every line it matched. Exit 0: the line came and starts with
EXPECTED (and the --also lines came); 1: otherwise, or nothing in time;
77: no chromium (2 with ONB_WGSL_REQUIRED=1).
"""
import argparse
import functools
import http.server
import os
import pathlib
import shutil
import sys
import tempfile
import threading
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tools" / "wgsl"))
import headless  # noqa: E402 (tools/wgsl/headless.py)



class Handler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass

    def do_GET(self):
        # Only what the page may fetch: its own folder and the shaders.
        if not (self.path.startswith("/web/") or self.path.startswith("/shaders/")):
            self.send_error(404)
            return
        super().do_GET()


def console_message(line):
    """The message of a Chromium console line: INFO:CONSOLE(..)] "text", source: ..."""
    start = line.find('"')
    end = line.rfind('", source:')
    return line[start + 1:end] if start >= 0 and end > start else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("root", type=pathlib.Path)
    ap.add_argument("query")
    ap.add_argument("prefix")
    ap.add_argument("expected")
    ap.add_argument("--also", action="append", default=[])
    ap.add_argument("--timeout", type=float, default=120)
    args = ap.parse_args()
    if shutil.which("chromium") is None:
        print("web_test.py: chromium: not installed (Debian package chromium)")
        return 2 if os.environ.get("ONB_WGSL_REQUIRED") == "1" else 77
    handler = functools.partial(Handler, directory=str(args.root.resolve()))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/web/index.html?{args.query}"
    start = time.monotonic()
    found, lines, also = None, [], {}
    with tempfile.TemporaryDirectory(prefix="onb-web-") as profile:
        browser = headless.start(url, profile)
        done = threading.Event()

        def read():
            nonlocal found
            for line in browser.stderr:
                if "CONSOLE" not in line:
                    continue
                lines.append(line)
                message = console_message(line)
                for p in args.also:
                    if message and message.startswith(p) and p not in also:
                        also[p] = message
                if message and message.startswith(args.prefix) and found is None:
                    found = message
                    done.set()

        threading.Thread(target=read, daemon=True).start()
        done.wait(args.timeout)
        headless.stop(browser)
    server.shutdown()
    took = time.monotonic() - start
    if found is None:
        sys.stderr.write("".join(lines[-20:]))
        print(f"web_test.py: no console line '{args.prefix}...' within {args.timeout:g} s ({url})")
        return 1
    for p in args.also:
        if p not in also:
            print(f"web_test.py: no console line '{p}...' before '{found}'")
            return 1
        print(f"web_test.py: {also[p]}")
    print(f"web_test.py: {found} ({took:.1f} s)")
    if not found.startswith(args.expected):
        print(f"web_test.py: expected a line starting '{args.expected}'")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
