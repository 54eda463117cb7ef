#!/usr/bin/env python3
"""What inspections cost on a full store: a 50-feature plan and 1000
inspections of it in SQLite (each feature measured, one in ten re-measured),
written straight into the store, then timed through `monosl serve`:

- the inspection view's requests (GET /api/inspections/{id}, GET
  /api/plans/{plan}/spc?parts=25) over one keep-alive connection, median of 30;
- the view in headless Chromium: from asking for /#inspection-{id} until the
  page shows the inspection (its markers drawn), median of 5;
- the DFQ export of the 1000 inspections (GET /api/inspections.dfq), median of 5;
- GET /api/results?limit=20 as the baseline of a cheap request, same run.

    python3 bench/station_inspections.py build/apps/monosl/monosl
"""
import http.client, json, os, random, re, shutil, sqlite3, statistics, subprocess, sys, tempfile, time

FEATURES, PARTS = 50, 1000


def start(binary, folder):
    p = subprocess.Popen([binary, "serve", "--config", folder + "/station.yaml", "--port", "0", "--data", folder + "/data"],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    for line in p.stdout:
        m = re.search(r"open http://127.0.0.1:(\d+)", line)
        if m:
            return p, int(m.group(1))
    raise RuntimeError("monosl serve did not start")


def timed(port, path, n):
    c = http.client.HTTPConnection("127.0.0.1", port)
    t, size = [], 0
    for _ in range(n):
        s = time.perf_counter()
        c.request("GET", path)
        r = c.getresponse()
        body = r.read()
        t.append(time.perf_counter() - s)
        assert r.status == 200, (path, r.status, body[:200])
        size = len(body)
    c.close()
    return statistics.median(t) * 1000, size


def fill(folder, plan_id):
    rng = random.Random(30)
    db = sqlite3.connect(folder + "/data/results.sqlite")
    now = int(time.time() * 1000) - PARTS * 60_000
    for part in range(PARTS):
        started = now + part * 60_000
        cur = db.execute("INSERT INTO inspections (station, plan_id, plan, part_id, operator, started_ms, completed_ms) VALUES "
                         "('station', ?, 'door50', ?, 'bench', ?, ?)", (plan_id, f"VIN{part:06d}", started, started + 50_000))
        inspection = cur.lastrowid
        for f in range(FEATURES):
            for again in range(2 if rng.random() < 0.1 else 1):
                values = json.dumps({"gap_mm": rng.gauss(4.0, 0.05), "flush_mm": rng.gauss(0.0, 0.08)})
                cur = db.execute("INSERT INTO inspection_features (inspection_id, feature, kind, result_id, status, verdict, feature_values, "
                                 "reason, time_ms) VALUES (?, ?, 'measured', 0, 'ok', 'pass', ?, '', ?)",
                                 (inspection, f"f{f:02d}", values, started + 1000 * f + again))
                db.execute("UPDATE inspection_features SET superseded_by = ? WHERE inspection_id = ? AND feature = ? AND superseded_by = 0 "
                           "AND id <> ?", (cur.lastrowid, inspection, f"f{f:02d}", cur.lastrowid))
    db.commit()
    db.close()
    return inspection


def browser_view(port, inspection, n=5):
    """The median time the page takes to show the inspection (its 50 markers), and to show the
    station without one (its module panel): the same page, the same run, the baseline."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.support.ui import WebDriverWait
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1400"]:
        options.add_argument(a)
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    times = {"inspection": [], "modules": []}
    try:
        for _ in range(n + 1):  # the first warms the browser's cache of the page's files
            for what, url, shown in [("inspection", f"/#inspection-{inspection}", f"#markers .marker"), ("modules", "/", "#modules .panel")]:
                d.get("about:blank")
                s = time.perf_counter()
                d.get(f"http://127.0.0.1:{port}{url}")
                WebDriverWait(d, 30, poll_frequency=0.005).until(
                    lambda d: d.execute_script("return document.querySelectorAll(arguments[0]).length", shown) == (FEATURES if what == "inspection" else 1))
                times[what].append(time.perf_counter() - s)
    finally:
        d.quit()
    return {k: statistics.median(v[1:]) * 1000 for k, v in times.items()}


def main():
    binary = sys.argv[1]
    folder = tempfile.mkdtemp(prefix="monosl-bench-inspections-")
    plan = {"plan": "door50", "product": "bench door", "features": [
        {"name": f"f{f:02d}", "module": "door", "gap_mm": {"nominal": 4.0, "tolerance": 0.3}, "flush_mm": {"nominal": 0.0, "tolerance": 0.5},
         "marker": [0.02 + 0.96 * (f % 10) / 9, 0.1 + 0.8 * (f // 10) / 4]} for f in range(FEATURES)]}
    json.dump(plan, open(folder + "/plan.json", "w"))
    open(folder + "/station.yaml", "w").write("plans: [plan.json]\nmodules:\n  - {name: door, measure: gapflush, source: 'sim:gapflush?frames=2'}\n")
    p, port = start(binary, folder)
    c = http.client.HTTPConnection("127.0.0.1", port)
    c.request("GET", "/api/plans")
    plan_id = json.loads(c.getresponse().read())["plans"][0]["version"]
    c.close()
    p.terminate()
    p.wait()
    s = time.perf_counter()
    newest = fill(folder, plan_id)
    print(f"filled {PARTS} inspections x {FEATURES} features in {time.perf_counter() - s:.1f} s; store "
          f"{os.path.getsize(folder + '/data/results.sqlite') / 1e6:.1f} MB")
    p, port = start(binary, folder)
    try:
        for path, n in [("/api/results?limit=20", 30), (f"/api/inspections/{newest}", 30), (f"/api/inspections/{newest - PARTS // 2}", 30),
                        ("/api/plans/door50/spc?parts=25", 30), ("/api/inspections?plan=door50&limit=20", 30), ("/api/inspections.dfq?plan=door50", 5)]:
            ms, size = timed(port, path, n)
            print(f"{path:44s} median {ms:8.1f} ms  ({size / 1e3:.0f} kB)")
        view = browser_view(port, newest)
        print(f"{'Chromium: the page to the inspection shown':44s} median {view['inspection']:8.1f} ms")
        print(f"{'Chromium: the page to its module panel':44s} median {view['modules']:8.1f} ms  (baseline)")
    finally:
        p.terminate()
        p.wait()
        shutil.rmtree(folder)


main()
