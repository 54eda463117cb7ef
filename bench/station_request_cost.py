#!/usr/bin/env python3
"""What the station's read requests cost, one monosl against another: each
serves a one-module station (the small simulated slip sensor) with 20
stored results, and 300 sequential requests of each path go over one
keep-alive connection; the median latency is printed, two rounds, the two
binaries alternated.

    python3 bench/station_request_cost.py BEFORE/monosl AFTER/monosl
"""
import http.client, re, shutil, subprocess, sys, tempfile, time, statistics
def start(binary):
    d = tempfile.mkdtemp()
    cfg = d + "/s.yaml"
    open(cfg, "w").write("modules:\n  - {name: gripper, measure: slip, sensor: slip, source: 'sim:slip_sequence?sensor=slip'}\n")
    p = subprocess.Popen([binary, "serve", "--config", cfg, "--port", "0", "--data", d + "/data"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    for line in p.stdout:
        m = re.search(r"open http://127.0.0.1:(\d+)", line)
        if m: return p, int(m.group(1)), d
def cost(port, path, n=300):
    c = http.client.HTTPConnection("127.0.0.1", port)
    t = []
    for _ in range(n):
        s = time.perf_counter(); c.request("GET", path); r = c.getresponse(); r.read(); t.append(time.perf_counter() - s)
    c.close()
    return statistics.median(t) * 1000
res = {}
for rnd in range(2):
    for name, b in [("old", sys.argv[1]), ("new", sys.argv[2])]:
        p, port, d = start(b)
        for _ in range(20):
            c = http.client.HTTPConnection("127.0.0.1", port); c.request("POST", "/api/modules/gripper/measure", body=b""); c.getresponse().read(); c.close()
        for path in ["/api/results?limit=20", "/api/modules", "/api/results/5", "/metrics"]:
            res.setdefault((name, path), []).append(cost(port, path))
        p.terminate(); p.wait(); shutil.rmtree(d)
for path in ["/api/results?limit=20", "/api/modules", "/api/results/5", "/metrics"]:
    print(f"{path:24s} median ms  old {res[('old',path)]}  new {res[('new',path)]}")
