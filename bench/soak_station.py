#!/usr/bin/env python3
"""The station left alone: `monosl serve --demo` for MINUTES (30) with its page
open in headless Chromium, a person's Measure press on the page every 30 s,
and a poller following GET /api/results?after=… as a plant's historian does.

At the end it checks what a plant engineer would: the poller saw every
stored id exactly once, the page shows each module's newest result, no image
on the page is broken, the server's memory is flat (RSS growth from the
first sample after warm-up to the last ≤ 10 %) and the data folder's
overlays stay within keep_overlays per module.

    python3 bench/soak_station.py --monosl build/apps/monosl/monosl [--minutes 30]

Needs chromium, chromedriver and python3-selenium (scripts/install-deps).
Prints one line per minute and the summary; exits 1 if a check fails.
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By


def get(url, timeout=30):
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return json.loads(r.read())


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return 0.0


def folder_bytes(path):
    total, files = 0, 0
    for root, _, names in os.walk(path):
        for n in names:
            try:
                total += os.path.getsize(os.path.join(root, n))
                files += 1
            except OSError:
                pass
    return total, files


class Poller(threading.Thread):
    """Follows after= from 0, 50 at a time, once a second, as a historian would."""

    def __init__(self, url):
        super().__init__(daemon=True)
        self.url, self.seen, self.stop, self.errors = url, [], threading.Event(), 0

    def run(self):
        cursor = 0
        while not self.stop.is_set():
            try:
                page = get(f"{self.url}/api/results?after={cursor}&limit=50")["results"]
            except OSError:
                self.errors += 1
                page = []
            self.seen += [r["id"] for r in page]
            if page:
                cursor = page[-1]["id"]
            if len(page) < 50:
                self.stop.wait(1.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--monosl", required=True)
    parser.add_argument("--minutes", type=float, default=30)
    parser.add_argument("--warm-up-minutes", type=float, default=2, help="RSS growth is measured from the end of this")
    args = parser.parse_args()

    folder = tempfile.mkdtemp(prefix="monosl-soak-")
    keep_overlays = 500  # the demo's cap, per module
    data = os.path.join(folder, "data")
    server = subprocess.Popen([args.monosl, "serve", "--demo", "--port", "0", "--data", data], stdout=subprocess.PIPE,
                              stderr=open(os.path.join(folder, "serve.log"), "wb"), text=True)
    url = None
    for line in server.stdout:
        found = re.search(r"open (http://\S+?)/?$", line.strip())
        if found:
            url = found.group(1)
            break
    if not url:
        sys.exit("monosl serve did not start")

    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1600",
              f"--user-data-dir={folder}/chromium"]:
        options.add_argument(a)
    browser = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    browser.get(url + "/")
    poller = Poller(url)
    poller.start()

    start = time.time()
    samples, presses, not_live = [], 0, 0
    next_press = start + 30
    print(f"monosl serve --demo soak: {args.minutes:g} min, page in headless Chromium, a poller on after=, a press every 30 s")
    print(" min  results  polled   RSS MB  overlays (files, MB)  db MB  page")
    while time.time() - start < args.minutes * 60:
        time.sleep(10)
        now = time.time()
        if now >= next_press:
            browser.find_element(By.CSS_SELECTOR, f"#panel-{'door' if presses % 2 == 0 else 'panel'} button.measure").click()
            presses += 1
            next_press += 30
        connection = browser.execute_script("return document.getElementById('connection').textContent")
        not_live += connection != "live"
        overlay_bytes, overlay_files = folder_bytes(os.path.join(data, "overlays"))
        db_bytes = sum(os.path.getsize(os.path.join(data, f)) for f in os.listdir(data) if f.startswith("results.sqlite"))
        count = get(url + "/api/station")["results"]
        samples.append({"t": now - start, "rss": rss_mb(server.pid), "overlay_bytes": overlay_bytes, "overlay_files": overlay_files,
                        "db": db_bytes, "results": count})
        if len(samples) % 6 == 0:
            s = samples[-1]
            print(f"{s['t'] / 60:4.0f}  {count:7d}  {len(poller.seen):6d}  {s['rss']:7.1f}  {overlay_files:5d} {overlay_bytes / 1e6:7.1f}"
                  f"          {db_bytes / 1e6:5.1f}  {connection}", flush=True)

    # The end: the poller catches up with what is stored now, while the demo goes on.
    def stored_ids():
        ids, cursor = [], 0
        while True:
            page = get(f"{url}/api/results?after={cursor}&limit=1000")["results"]
            if not page:
                return ids
            ids += [r["id"] for r in page]
            cursor = page[-1]["id"]

    target = len(stored_ids())
    deadline = time.time() + 60
    while len(poller.seen) < target and time.time() < deadline:
        time.sleep(0.5)
    poller.stop.set()
    poller.join(30)
    stored = stored_ids()
    # The page shows each module's newest result (the gripper's changes every second: compared until they agree).
    deadline, newest, shown = time.time() + 30, {}, {}
    while time.time() < deadline:
        newest = {m["name"]: (m["last_result"] or {}).get("id") for m in get(url + "/api/modules")}
        shown = {name: browser.execute_script("return document.getElementById(arguments[0]).dataset.lastId", f"panel-{name}")
                 for name in newest}
        if all(str(newest[n]) == shown[n] for n in newest):
            break
        time.sleep(0.2)
    broken = browser.execute_script(
        "return [...document.images].filter(i => !i.hidden && i.getAttribute('src') && i.complete && !i.naturalWidth).map(i => i.src)")
    browser.quit()
    server.send_signal(signal.SIGTERM)
    server.wait(timeout=60)

    seen = poller.seen
    warm = [s for s in samples if s["t"] >= args.warm_up_minutes * 60]
    growth = (warm[-1]["rss"] - warm[0]["rss"]) / warm[0]["rss"] * 100 if warm else float("nan")
    per_module = {m: len(os.listdir(os.path.join(data, "overlays", m))) for m in os.listdir(os.path.join(data, "overlays"))}
    largest = max((os.path.getsize(os.path.join(root, n)) for root, _, names in os.walk(os.path.join(data, "overlays")) for n in names),
                  default=0)
    first, last = samples[0], samples[-1]
    checks = {
        "poller saw every stored id once": len(seen) >= target and seen == stored[:len(seen)],
        "the page shows each module's newest result": all(str(newest[n]) == shown.get(n) for n in newest),
        "no image on the page is broken": not broken,
        "RSS growth after warm-up <= 10 %": growth <= 10,
        "overlays within keep_overlays per module": all(n <= keep_overlays for n in per_module.values()),
    }
    print()
    print(f"results stored: {len(stored)} ({len(stored) / (last['t'] / 60):.1f}/min); Measure presses on the page: {presses}")
    print(f"poller: {len(seen)} ids, {len(set(seen))} distinct, {len(set(stored[:len(seen)]) - set(seen))} missed, "
          f"{len(seen) - len(set(seen))} repeated, {poller.errors} failed polls")
    print(f"page: newest {newest}, shown {shown}; broken images {len(broken)}; samples not live {not_live} of {len(samples)}")
    print(f"server RSS {warm[0]['rss']:.1f} MB at {warm[0]['t'] / 60:.0f} min → {warm[-1]['rss']:.1f} MB at {warm[-1]['t'] / 60:.0f} min:"
          f" {growth:+.1f} %   (min {min(s['rss'] for s in warm):.1f}, max {max(s['rss'] for s in warm):.1f})")
    print(f"overlays per module {per_module} (cap {keep_overlays}), {last['overlay_bytes'] / 1e6:.1f} MB, largest file "
          f"{largest / 1e3:.0f} kB; bound {keep_overlays} x {len(per_module)} x largest = "
          f"{keep_overlays * len(per_module) * largest / 1e6:.0f} MB")
    print(f"overlay writing: {(last['overlay_bytes'] - first['overlay_bytes']) / max(1, last['t'] - first['t']) / 1e3:.1f} kB/s net "
          f"(the folder stops growing at its cap); store {first['db'] / 1e6:.1f} → {last['db'] / 1e6:.1f} MB "
          f"({(last['db'] - first['db']) / max(1, last['results'] - first['results']) / 1e3:.1f} kB a result)")
    for name, ok in checks.items():
        print(f"  {'ok  ' if ok else 'FAIL'} {name}")
    shutil.rmtree(folder, ignore_errors=True)
    sys.exit(0 if all(checks.values()) else 1)


if __name__ == "__main__":
    main()
