#!/usr/bin/python3
"""Opens a page in headless Chromium through the DevTools protocol (over a pipe, no network
port), collects what the page logged, and takes a screenshot.

    browser_check.py PAGE.html [--screenshot OUT.png]

Prints one line per problem (a console error or warning, an uncaught exception, a resource that
did not load, a request that left the machine) and "blank" if the screenshot is (almost) one
colour. Exit 0 when there is none, 1 when there are, 2 when the browser could not be driven.
Chromium is Debian's `chromium`; as root it needs --no-sandbox, and a fresh --user-data-dir.
"""

import argparse
import base64
import io
import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import time

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run",
         "--disable-default-apps", "--hide-scrollbars", "--remote-debugging-pipe"]


class Browser:
    def __init__(self, user_data_dir, width=1200, height=2400):
        to_chrome_r, self.to_chrome = os.pipe()
        self.from_chrome, from_chrome_w = os.pipe()

        def fds():  # the protocol's pipes are fds 3 (commands in) and 4 (messages out)
            a, b = os.dup(to_chrome_r), os.dup(from_chrome_w)
            os.dup2(a, 3)
            os.dup2(b, 4)

        exe = shutil.which("chromium") or shutil.which("chromium-browser")
        if exe is None:
            raise RuntimeError("no chromium (Debian package chromium)")
        self.proc = subprocess.Popen(
            [exe, *FLAGS, f"--user-data-dir={user_data_dir}", f"--window-size={width},{height}",
             "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            preexec_fn=fds, pass_fds=(3, 4))
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self.next_id = 0
        self.buffer = b""
        self.events = []

    def send(self, method, params=None, session=None):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.to_chrome, json.dumps(msg).encode() + b"\0")
        return self.wait(lambda m: m.get("id") == self.next_id, 30)

    def read(self, timeout):
        end = time.monotonic() + timeout
        while b"\0" not in self.buffer:
            left = end - time.monotonic()
            if left <= 0 or not select.select([self.from_chrome], [], [], left)[0]:
                return None
            chunk = os.read(self.from_chrome, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the protocol pipe")
            self.buffer += chunk
        raw, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(raw)

    def wait(self, pred, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            m = self.read(end - time.monotonic())
            if m is None:
                break
            if pred(m):
                if "error" in m:
                    raise RuntimeError(f"DevTools: {m['error']}")
                return m
            self.events.append(m)
        raise RuntimeError("DevTools: timed out")

    def close(self):
        try:
            os.write(self.to_chrome, json.dumps({"id": 0, "method": "Browser.close"}).encode() + b"\0")
            self.proc.wait(10)
        except (OSError, subprocess.TimeoutExpired):
            self.proc.kill()
            self.proc.wait()


def problems_of(events, page_url):
    out = []
    for m in events:
        method, p = m.get("method"), m.get("params", {})
        if method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "warning", "assert"):
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
            out.append(f"console {p['type']}: {text}")
        elif method == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            out.append(f"exception: {d.get('exception', {}).get('description', d.get('text'))}")
        elif method == "Log.entryAdded" and p.get("entry", {}).get("level") in ("error", "warning"):
            out.append(f"log {p['entry']['level']}: {p['entry'].get('text')} {p['entry'].get('url', '')}")
        elif method == "Network.loadingFailed":
            out.append(f"load failed: {p.get('errorText')}")
        elif method == "Network.requestWillBeSent":
            url = p.get("request", {}).get("url", "")
            if not (url.startswith("file:") or url.startswith("data:") or url == page_url):
                out.append(f"network request: {url}")
    return out


def blank(png):
    import matplotlib.image as mpimg  # noqa: PLC0415 (only needed here)
    import numpy as np  # noqa: PLC0415

    pixels = mpimg.imread(io.BytesIO(png), format="png")[..., :3]
    background = np.median(pixels.reshape(-1, 3), axis=0)
    differs = np.abs(pixels - background).sum(axis=2) > 0.1
    return differs.mean() < 0.01  # under 1 % of the pixels differ from the background


def check(page, screenshot=None):
    url = "file://" + os.path.abspath(page)
    with tempfile.TemporaryDirectory(prefix="adrc-chromium-") as profile:
        b = Browser(profile)
        try:
            target = b.send("Target.createTarget", {"url": "about:blank"})["result"]["targetId"]
            session = b.send("Target.attachToTarget", {"targetId": target, "flatten": True})["result"]["sessionId"]
            for domain in ("Runtime", "Log", "Network", "Page"):
                b.send(f"{domain}.enable", session=session)
            b.send("Page.navigate", {"url": url}, session=session)
            b.wait(lambda m: m.get("method") == "Page.loadEventFired", 60)
            time.sleep(0.5)
            shot = b.send("Page.captureScreenshot", {"format": "png"}, session=session)
            png = base64.b64decode(shot["result"]["data"])
            while (m := b.read(0.2)) is not None:
                b.events.append(m)
        finally:
            b.close()
    if screenshot:
        with open(screenshot, "wb") as f:
            f.write(png)
    problems = problems_of(b.events, url)
    if blank(png):
        problems.append("blank: the screenshot is one colour")
    return problems


def main(argv):
    ap = argparse.ArgumentParser(description="Checks a page in headless Chromium.")
    ap.add_argument("page")
    ap.add_argument("--screenshot")
    a = ap.parse_args(argv)
    try:
        problems = check(a.page, a.screenshot)
    except (RuntimeError, OSError, KeyError) as e:
        print(f"browser_check.py: {e}", file=sys.stderr)
        return 2
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
