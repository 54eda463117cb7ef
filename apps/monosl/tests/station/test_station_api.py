"""The HTTP API against the demonstration station: three simulated modules."""
import csv
import io
import json
import os
import threading
import time
import urllib.request

import cv2
import numpy as np

from conftest import patience, request, simulate


def measure(station, module, **kw):
    r = station.post(f"/api/modules/{module}/measure", **kw)
    assert r.status == 201, r.body
    return r.json()


def test_modules_describe_their_sensor_trigger_and_tolerances(demo):
    modules = {m["name"]: m for m in demo.get("/api/modules").json()}
    assert set(modules) == {"door", "panel", "gripper"}
    door = modules["door"]
    assert door["measure"] == "gapflush" and door["trigger"] == "request"
    assert door["sensor"]["image_width"] == 2590 and door["sensor"]["laser_lines"] == 5
    assert door["sensor"]["calibrated"] == "built-in" and len(door["sensor"]["hash"]) == 64
    assert door["tolerances"]["gap_mm"] == {"nominal": 4.0, "tolerance": 0.2}
    assert modules["gripper"]["sensor"]["laser_lines"] == 1
    assert modules["gripper"]["trigger"] == "continuous"


def test_a_measurement_is_judged_stored_and_listed(demo):
    r = measure(demo, "door")
    assert r["module"] == "door" and r["status"] == "ok"
    assert abs(r["values"]["gap_mm"] - 4.1) < 0.05  # the simulated joint: gap 4.1, flush 0.3
    assert abs(r["values"]["flush_mm"] - 0.3) < 0.05
    assert r["verdict"] == "pass"
    assert r["software_version"] and len(r["sensor_hash"]) == 64
    stored = demo.get(f"/api/results/{r['id']}").json()
    assert stored["result"] == r["result"] and stored["time"] == r["time"]
    listed = demo.get("/api/results?module=door").json()["results"]
    assert [x["id"] for x in listed] == [r["id"]]
    modules = {m["name"]: m for m in demo.get("/api/modules").json()}
    assert modules["door"]["last_result"]["id"] == r["id"]


def test_the_overlay_is_a_small_jpeg_of_the_frame(demo):
    r = measure(demo, "panel")
    assert abs(r["values"]["angle_deg"] - 30.0) < 0.05
    assert r["overlay"].endswith(".jpg")
    jpeg = demo.get(r["overlay"])
    assert jpeg.status == 200 and jpeg.headers["Content-Type"] == "image/jpeg"
    image = cv2.imdecode(np.frombuffer(jpeg.body, np.uint8), cv2.IMREAD_COLOR)
    # The page's size: 800 px wide for a 2590 × 1942 frame, a tenth of the lossless 1280 px PNG it was.
    assert image.shape[1] == 800 and abs(image.shape[0] - 800 * 1942 / 2590) < 2
    assert len(jpeg.body) < 150_000, len(jpeg.body)
    assert demo.get(r["overlay"].replace(".jpg", ".png")).status == 404
    assert demo.get("/api/results/999999/overlay.jpg").status == 404


def test_results_filter_by_module_time_id_and_limit(demo):
    ids = [measure(demo, "door")["id"] for _ in range(3)]
    doors = demo.get("/api/results?module=door").json()["results"]
    assert [x["id"] for x in doors] == ids[::-1]
    assert [x["id"] for x in demo.get("/api/results?module=door&limit=2").json()["results"]] == ids[:0:-1]
    # after= is for polling: the oldest that follow the cursor, oldest first.
    assert [x["id"] for x in demo.get(f"/api/results?module=door&after={ids[0]}").json()["results"]] == ids[1:]
    since = doors[0]["time"]
    assert all(x["time"] >= since for x in demo.get(f"/api/results?since={since}").json()["results"])
    assert demo.get("/api/results?since=2999-01-01T00:00:00Z").json()["results"] == []
    for bad in ["limit=0", "limit=abc", "after=-1", "since=yesterday", "module=roof", "verdict=maybe", "status=OK!",
                "since=2026-12-16T25:00:00Z", "since=2026-12-16T10:00:00Zjunk", "since=2026-12-16T10:00:00"]:
        r = demo.get(f"/api/results?{bad}")
        assert r.status == 400, bad
        assert r.json()["error"]


def quick_station(start_station, folder):
    """A station of one quick request-triggered module (the small simulated slip sensor)."""
    config = os.path.join(folder, "quick.yaml")
    with open(config, "w") as f:
        f.write("station: quick\nmodules:\n  - {name: hand, measure: slip, sensor: slip, source: 'sim:slip_sequence?sensor=slip', "
                "tolerances: {increment_mm: {nominal: 0, tolerance: 0.5}}}\n")
    return start_station("--config", config)


def test_a_poller_following_after_sees_every_result_once(start_station, folder):
    quick = quick_station(start_station, folder)
    ids = [measure(quick, "hand")["id"] for _ in range(5)]
    seen, cursor = [], 0
    while True:
        page = quick.get(f"/api/results?after={cursor}&limit=2").json()["results"]
        if not page:
            break
        seen += [x["id"] for x in page]
        cursor = page[-1]["id"]
    assert seen == ids


def test_since_takes_the_offset_of_its_zone(start_station, folder):
    demo = quick_station(start_station, folder)
    r = measure(demo, "hand")
    when = r["time_ms"] // 1000 * 1000  # whole seconds
    as_utc = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(when / 1000))
    five_hours_east = time.strftime("%Y-%m-%dT%H:%M:%S+05:00", time.gmtime(when / 1000 + 5 * 3600))
    ids = lambda since: [x["id"] for x in demo.get(f"/api/results?since={since}".replace("+", "%2B")).json()["results"]]
    assert ids(as_utc) == [r["id"]]
    assert ids(five_hours_east) == [r["id"]]  # the same moment
    ahead = time.strftime("%Y-%m-%dT%H:%M:%S-05:00", time.gmtime(when / 1000 + 5 * 3600))
    assert ids(ahead) == []  # ten hours later


def test_csv_export_has_a_row_per_result_with_its_own_modules_values(demo):
    r = measure(demo, "door")
    panel = measure(demo, "panel")
    rows = list(csv.DictReader(io.StringIO(demo.get("/api/results.csv?module=door").body.decode())))
    assert [int(x["id"]) for x in rows] == [r["id"]]
    assert abs(float(rows[0]["door.gap_mm"]) - r["values"]["gap_mm"]) < 1e-5
    assert rows[0]["verdict"] == "pass" and "panel.angle_deg" not in rows[0]
    both = {int(x["id"]): x for x in csv.DictReader(io.StringIO(demo.get("/api/results.csv").body.decode()))}
    # The door's result has a distance_mm of its own (the sensor's standoff): not the panel's column.
    assert both[r["id"]]["panel.distance_mm"] == "" and "distance_mm" in r["result"]
    assert abs(float(both[panel["id"]]["panel.distance_mm"]) - panel["values"]["distance_mm"]) < 1e-3
    assert both[panel["id"]]["door.gap_mm"] == ""


def test_csv_export_takes_the_status_and_verdict_filters_and_every_row(start_station, folder):
    quick = quick_station(start_station, folder)
    strict = b'{"increment_mm": {"nominal": 0.5, "tolerance": 0.01}}'
    assert quick.put("/api/modules/hand/tolerances", strict, {"Content-Type": "application/json"}).status == 200
    failing = measure(quick, "hand")
    assert failing["verdict"] == "fail"
    assert quick.put("/api/modules/hand/tolerances", b'{}', {"Content-Type": "application/json"}).status == 200
    unjudged = measure(quick, "hand")
    assert unjudged["verdict"] == "none"
    loose = b'{"increment_mm": {"nominal": 0, "tolerance": 0.5}}'
    assert quick.put("/api/modules/hand/tolerances", loose, {"Content-Type": "application/json"}).status == 200
    passing = [measure(quick, "hand")["id"] for _ in range(2)]
    ids = lambda q: [int(x["id"]) for x in csv.DictReader(io.StringIO(quick.get(f"/api/results.csv?{q}").body.decode()))]
    assert ids("verdict=fail") == [failing["id"]]
    assert ids("verdict=none") == [unjudged["id"]]
    assert ids("verdict=pass&status=ok") == passing[::-1]
    assert ids("status=not-ok") == []
    assert ids("") == passing[::-1] + [unjudged["id"], failing["id"]]
    assert ids("limit=1") == passing[:0:-1]
    api = [x["id"] for x in quick.get("/api/results?verdict=pass").json()["results"]]
    assert api == passing[::-1]


def test_an_uploaded_image_is_measured(demo, folder):
    joint = simulate(folder, "gapflush", "--gap", "3.8", "--flush", "-0.2")
    png = open(os.path.join(joint, "image.png"), "rb").read()
    r = measure(demo, "door", body=png, headers={"Content-Type": "image/png"})
    assert r["frame_name"] == "upload:image"
    assert abs(r["values"]["gap_mm"] - 3.8) < 0.05 and abs(r["values"]["flush_mm"] + 0.2) < 0.05
    assert r["verdict"] == "fail"  # flush −0.2 is outside 0.3 ± 0.15
    boundary = "monoslboundary"
    form = (f"--{boundary}\r\nContent-Disposition: form-data; name=\"image\"; filename=\"part7.png\"\r\n"
            "Content-Type: image/png\r\n\r\n").encode() + png + f"\r\n--{boundary}--\r\n".encode()
    r = measure(demo, "door", body=form, headers={"Content-Type": f"multipart/form-data; boundary={boundary}"})
    assert r["frame_name"] == "upload:part7.png" and abs(r["values"]["gap_mm"] - 3.8) < 0.05


def test_tolerances_set_while_running_survive_a_restart_and_are_stored_with_each_result(start_station, folder):
    first = quick_station(start_station, folder)
    band = {"increment_mm": {"nominal": 0.5, "tolerance": 0.01}}
    assert first.put("/api/modules/hand/tolerances", json.dumps(band).encode(), {"Content-Type": "application/json"}).status == 200
    assert first.stop() == 0
    second = quick_station(start_station, folder)
    modules = {m["name"]: m for m in second.get("/api/modules").json()}
    assert modules["hand"]["tolerances"] == band
    r = measure(second, "hand")
    assert r["verdict"] == "fail" and r["tolerances"] == band
    assert second.get(f"/api/results/{r['id']}").json()["tolerances"] == band


def test_the_state_says_measuring_while_a_module_measures(demo):
    """Announced on the event stream before the result, and seen by a poller meanwhile."""
    announced, ready = [], threading.Event()

    def listen():
        with urllib.request.urlopen(demo.url + "/api/events", timeout=patience(60)) as stream:
            ready.set()
            event = None
            for raw in stream:
                line = raw.decode().rstrip("\n")
                if line.startswith("event: "):
                    event = line[7:]
                elif line.startswith("data: ") and event in ("status", "result"):
                    data = json.loads(line[6:])
                    if data["module"] == "door":
                        announced.append(data["state"] if event == "status" else "result")
                        if event == "result":
                            return

    listener = threading.Thread(target=listen, daemon=True)
    listener.start()
    assert ready.wait(patience(10))
    polled = set()
    measuring = threading.Thread(target=lambda: measure(demo, "door"))
    measuring.start()
    while measuring.is_alive():
        polled.add({m["name"]: m for m in demo.get("/api/modules").json()}["door"]["state"])
    listener.join(patience(30))
    assert announced[:2] == ["measuring", "result"], announced
    assert "measuring" in polled, polled
    assert {m["name"]: m for m in demo.get("/api/modules").json()}["door"]["state"] == "idle"


def test_tolerances_change_while_running(demo):
    r = demo.put("/api/modules/door/tolerances", json.dumps({"gap_mm": {"nominal": 5.0, "tolerance": 0.1}}).encode(),
                 {"Content-Type": "application/json"})
    assert r.status == 200, r.body
    assert measure(demo, "door")["verdict"] == "fail"
    modules = {m["name"]: m for m in demo.get("/api/modules").json()}
    assert modules["door"]["tolerances"] == {"gap_mm": {"nominal": 5.0, "tolerance": 0.1}}


def test_capability_over_the_last_results(demo):
    values = [measure(demo, "door")["values"]["gap_mm"] for _ in range(4)]
    cap = {m["name"]: m for m in demo.get("/api/modules").json()}["door"]["capability"]["gap_mm"]
    assert cap["count"] == 4
    mean, sd = np.mean(values), np.std(values, ddof=1)
    assert abs(cap["mean"] - mean) < 1e-9 and abs(cap["sd"] - sd) < 1e-9
    assert abs(cap["cp"] - 0.4 / (6 * sd)) < 1e-6 * cap["cp"]
    assert abs(cap["cpk"] - min(4.2 - mean, mean - 3.8) / (3 * sd)) < 1e-6 * abs(cap["cpk"])


def test_the_event_stream_announces_each_new_result(demo):
    seen, ready = [], threading.Event()

    def listen():
        with urllib.request.urlopen(demo.url + "/api/events", timeout=patience(60)) as stream:
            ready.set()
            event = None
            for raw in stream:
                line = raw.decode().rstrip("\n")
                if line.startswith("event: "):
                    event = line[7:]
                elif line.startswith("data: ") and event == "result":
                    result = json.loads(line[6:])
                    if result["module"] == "door":
                        seen.append(result["id"])
                        if len(seen) == 2:
                            return

    listener = threading.Thread(target=listen, daemon=True)
    listener.start()
    assert ready.wait(patience(10))
    time.sleep(0.2)
    ids = [measure(demo, "door")["id"] for _ in range(2)]
    listener.join(patience(30))
    assert seen == ids


def test_metrics_count_frames_measurements_and_latency(demo):
    for _ in range(2):
        measure(demo, "door")
    text = demo.get("/metrics").body.decode()
    assert 'monosl_frames_total{module="door"} 2' in text
    assert 'monosl_measurements_total{module="door",status="ok"} 2' in text
    assert 'monosl_measurement_seconds_count{module="door"} 2' in text
    assert 'monosl_measurement_seconds_bucket{module="door",le="+Inf"} 2' in text
    assert "# TYPE monosl_measurement_seconds histogram" in text
    assert 'monosl_http_requests_total{code="201"}' in text
    assert "# TYPE monosl_store_errors_total counter" in text
    # The continuous module measures by itself.
    assert 'monosl_measurements_total{module="gripper",status="ok"}' in text


def test_the_page_and_its_assets_are_served(demo):
    page = demo.get("/")
    assert page.status == 200 and b"<title>monosl station</title>" in page.body
    for asset in ["app.js", "charts.js", "style.css"]:
        assert demo.get(f"/assets/{asset}").status == 200
    assert demo.get("/assets/nothing.js").status == 404


def test_results_survive_a_restart(start_station):
    first = start_station("--demo")
    r = measure(first, "door")
    assert first.stop() == 0
    second = start_station("--demo")
    assert second.get(f"/api/results/{r['id']}").json()["result"] == r["result"]


def test_a_station_on_postgresql(start_station, postgres):
    station = start_station("--demo", "--db", postgres)
    assert station.get("/api/station").json()["store"].startswith("PostgreSQL postgresql://postgres@127.0.0.1")
    r = measure(station, "door")
    assert station.get(f"/api/results/{r['id']}").json()["values"] == r["values"]
    assert [x["id"] for x in station.get("/api/results?module=door").json()["results"]] == [r["id"]]


def test_a_configuration_file_with_a_watched_folder(start_station, folder):
    frames = os.path.join(folder, "incoming")
    os.makedirs(frames)
    with open(os.path.join(folder, "station.yaml"), "w") as f:
        f.write("station: line1\nmodules:\n  - name: door\n    measure: gapflush\n    source: dir:incoming?watch=1\n"
                "    trigger: continuous\n    tolerances: {gap_mm: {nominal: 4.5, tolerance: 0.1}}\n")
    station = start_station("--config", os.path.join(folder, "station.yaml"))
    assert "station line1, 1 module, results in" in station.banner[0], station.banner
    joint = simulate(folder, "gapflush", "--gap", "4.5")
    os.rename(os.path.join(joint, "image.png"), os.path.join(frames, "joint1.png"))
    deadline = time.time() + patience(30)
    while time.time() < deadline and not station.get("/api/results").json()["results"]:
        time.sleep(0.2)
    results = station.get("/api/results").json()["results"]
    assert len(results) == 1
    assert results[0]["frame_name"].endswith("joint1.png")
    assert abs(results[0]["values"]["gap_mm"] - 4.5) < 0.05 and results[0]["verdict"] == "pass"
