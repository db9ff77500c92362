"""Headless Chromium with WebGPU on SwiftShader, for tools/wgsl/chromium_run.py
and tests/web_test.py: the flags, a start in a process group of its own, and a
stop that ends the whole group (Chromium's renderer and GPU processes too).
The page's console lines come on the browser's stderr (`--enable-logging`).
"""
import os
import signal
import subprocess

FLAGS = ["--headless=new", "--no-sandbox", "--enable-unsafe-webgpu", "--enable-features=Vulkan",
         "--use-webgpu-adapter=swiftshader", "--enable-logging=stderr", "--v=0", "--no-first-run",
         "--no-default-browser-check", "--disable-extensions"]


def start(url, profile, chromium="chromium"):
    """Chromium on URL with its profile in PROFILE; its stderr is a text pipe."""
    return subprocess.Popen([chromium, *FLAGS, f"--user-data-dir={profile}", url],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            errors="replace", start_new_session=True)


def stop(browser):
    """SIGTERM to the group start() made, SIGKILL if it has not ended in 10 s."""
    os.killpg(browser.pid, signal.SIGTERM)
    try:
        browser.wait(10)
    except subprocess.TimeoutExpired:
        os.killpg(browser.pid, signal.SIGKILL)
        browser.wait()
