#!/usr/bin/env python3
"""A screenshot of web/index.html once it has logged a given console line,
in headless Chromium (WebGPU on SwiftShader), through the DevTools protocol
on a pipe: serves the repository on a loopback port, opens the page, waits
for the line, captures the whole page as PNG. For the README's picture:

  /usr/bin/python3 tools/web_screenshot.py "check&method=branchless" "onb check: " docs/charts/web-page.png --width 1280
tests/web_render_test.sh takes the live view's canvas alone (--element view).
Exit 1: no such line within --timeout seconds.
"""
import argparse
import base64
import functools
import http.server
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import threading

ROOT = pathlib.Path(__file__).resolve().parents[1]
FLAGS = ["--headless=new", "--no-sandbox", "--enable-unsafe-webgpu", "--enable-features=Vulkan",
         "--use-webgpu-adapter=swiftshader", "--no-first-run", "--no-default-browser-check", "--hide-scrollbars",
         "--remote-debugging-pipe"]


class Handler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


class Pipe:
    """CDP over --remote-debugging-pipe: JSON messages ending in NUL, commands on fd 3, replies on fd 4."""

    def __init__(self, write, read):
        self.write, self.read, self.buffer, self.next_id = write, read, b"", 0

    def send(self, method, params=None, session=None):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.write, json.dumps(message).encode() + b"\0")
        return self.next_id

    def messages(self):
        while True:
            while b"\0" not in self.buffer:
                chunk = os.read(self.read, 1 << 16)
                if not chunk:
                    return
                self.buffer += chunk
            raw, self.buffer = self.buffer.split(b"\0", 1)
            yield json.loads(raw)

    def call(self, method, params=None, session=None):
        want = self.send(method, params, session)
        for m in self.messages():
            if m.get("id") == want:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m["result"]
        raise RuntimeError(f"{method}: the browser closed the pipe")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("query")
    ap.add_argument("prefix")
    ap.add_argument("out", type=pathlib.Path)
    ap.add_argument("--width", type=int, default=1000)
    ap.add_argument("--element", help="capture only the element of this id (e.g. view, the live view's canvas)")
    ap.add_argument("--timeout", type=float, default=120)
    args = ap.parse_args()
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Handler, directory=str(ROOT)))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_address[1]}/web/index.html?{args.query}"
    to_browser, from_browser = os.pipe(), os.pipe()

    def child_fds():
        os.dup2(to_browser[0], 3)
        os.dup2(from_browser[1], 4)

    with tempfile.TemporaryDirectory(prefix="onb-shot-") as profile:
        browser = subprocess.Popen(["chromium", *FLAGS, f"--user-data-dir={profile}",
                                    f"--window-size={args.width},1000", "about:blank"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, pass_fds=(3, 4),
                                   preexec_fn=child_fds, start_new_session=True)
        os.close(to_browser[0])
        os.close(from_browser[1])
        pipe = Pipe(to_browser[1], from_browser[0])
        timer = threading.Timer(args.timeout, browser.kill)
        timer.start()
        try:
            page = next(t for t in pipe.call("Target.getTargets")["targetInfos"] if t["type"] == "page")
            session = pipe.call("Target.attachToTarget", {"targetId": page["targetId"], "flatten": True})["sessionId"]
            pipe.call("Runtime.enable", session=session)
            pipe.call("Page.enable", session=session)
            pipe.call("Page.navigate", {"url": url}, session=session)
            line = None
            for m in pipe.messages():
                if m.get("method") == "Runtime.consoleAPICalled":
                    text = " ".join(str(a.get("value", "")) for a in m["params"]["args"])
                    if text.startswith(args.prefix):
                        line = text
                        break
            if line is None:
                print(f"web_screenshot.py: no console line '{args.prefix}...' ({url})")
                return 1
            params = {"format": "png", "captureBeyondViewport": True}
            if args.element:
                rect = pipe.call("Runtime.evaluate", {"returnByValue": True, "expression":
                                 f"(r => [r.x + scrollX, r.y + scrollY, r.width, r.height])"
                                 f"(document.getElementById({json.dumps(args.element)}).getBoundingClientRect())"},
                                 session=session)["result"]["value"]
                params["clip"] = dict(zip(["x", "y", "width", "height"], rect), scale=1)
            shot = pipe.call("Page.captureScreenshot", params, session=session)
            args.out.write_bytes(base64.b64decode(shot["data"]))
            print(f"web_screenshot.py: {line}; {args.out}")
            return 0
        finally:
            timer.cancel()
            browser.kill()  # the process this script started
            browser.wait()
            server.shutdown()


if __name__ == "__main__":
    sys.exit(main())
