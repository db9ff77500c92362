#!/usr/bin/env python3
"""Runs shaders/onb.wgsl and onb_tangent.wgsl in headless Chromium (Dawn and
Tint, WebGPU on SwiftShader) on the inputs that `onb_wgsl export DIR` wrote,
and writes the results beside them, as wgpu_run.py does.

It serves page.html on a loopback port of its own, the repository's shaders
and DIR's inputs read-only, and takes the page's results by POST. Chromium
runs with a fresh profile and is ended (its own process group) when the page
reports or after --timeout seconds.

Usage: chromium_run.py DIR [--chromium PATH] [--timeout SECONDS]
Exit 2: the page reported an error, or no report came in time.
"""
import argparse
import http.server
import json
import os
import pathlib
import re
import sys
import tempfile
import threading
import time

import headless  # beside this file

ROOT = pathlib.Path(__file__).resolve().parents[2]
RESULT = re.compile(r"^/result/((frames|pack|unpack)_[0-9]+\.bin)$")  # one per method id
TYPES = {".html": "text/html", ".js": "text/javascript", ".wgsl": "text/plain", ".json": "application/json"}


def make_handler(data_dir, state):
    files = {
        "/page.html": ROOT / "tools/wgsl/page.html",
        "/page.js": ROOT / "tools/wgsl/page.js",
        "/web/webgpu.js": ROOT / "web/webgpu.js",
        "/shaders/onb.wgsl": ROOT / "shaders/onb.wgsl",
        "/shaders/onb_tangent.wgsl": ROOT / "shaders/onb_tangent.wgsl",
        "/tools/wgsl/harness.wgsl": ROOT / "tools/wgsl/harness.wgsl",
    }
    for name in ("manifest.json", "normals.bin", "tangent_in.bin", "words_in.bin"):
        files[f"/data/{name}"] = data_dir / name

    class Handler(http.server.BaseHTTPRequestHandler):
        def log_message(self, *args):
            pass

        def reply(self, code, body=b"", kind="text/plain"):
            self.send_response(code)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def do_GET(self):
            path = files.get(self.path.split("?")[0])
            if path is None or not path.is_file():
                return self.reply(404)
            self.reply(200, path.read_bytes(), TYPES.get(path.suffix, "application/octet-stream"))

        def do_POST(self):
            body = self.rfile.read(int(self.headers.get("Content-Length", 0)))
            m = RESULT.match(self.path)
            if m:
                (data_dir / m.group(1)).write_bytes(body)
                return self.reply(200)
            if self.path == "/done":
                state["report"] = json.loads(body or b"{}")
                state["done"].set()
                return self.reply(200)
            self.reply(404)

    return Handler


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", type=pathlib.Path)
    ap.add_argument("--chromium", default="chromium")
    ap.add_argument("--timeout", type=float, default=120)
    args = ap.parse_args()
    if not (args.dir / "manifest.json").is_file():
        sys.exit(f"chromium_run.py: {args.dir}/manifest.json: missing (run `onb_wgsl export` first)")
    state = {"done": threading.Event(), "report": None}
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), make_handler(args.dir.resolve(), state))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/page.html"
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="onb-chromium-") as profile:
        browser = headless.start(url, profile, args.chromium)
        console = []
        reader = threading.Thread(target=lambda: console.extend(l for l in browser.stderr if "CONSOLE" in l),
                                  daemon=True)
        reader.start()
        finished = state["done"].wait(args.timeout)
        headless.stop(browser)
        reader.join(5)
    server.shutdown()
    report = state["report"] or {}
    if not finished or "error" in report:
        why = report.get("error", f"no report from the page within {args.timeout:g} s")
        sys.stderr.write("".join(console[-20:]))
        sys.exit(f"chromium_run.py: {why}")
    (args.dir / "adapter.txt").write_text(report["adapter"] + "\n")
    print(f"chromium_run.py: {report['adapter']}, {time.monotonic() - start:.1f} s")


if __name__ == "__main__":
    main()
