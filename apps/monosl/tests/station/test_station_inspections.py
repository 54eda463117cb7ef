"""Inspections over HTTP: a plan of six features measured on simulated
joints, with a re-measure and a skip, the report (HTML and PDF), the Q-DAS
DFQ export read back by a reader written from the format's field table, and
an inspection that goes on after the station is killed with SIGKILL."""
import json
import os
import shutil

from conftest import patience

# Six joints, each simulated with its own gap and flush (ground truth); "b-low" is out of its gap tolerance.
JOINTS = [("a-top", 4.05, 0.10), ("a-mid", 4.00, -0.05), ("a-low", 3.95, 0.20),
          ("b-top", 3.90, -0.20), ("b-low", 4.60, 0.15), ("sill", 5.00, 0.30)]


def write_station(folder):
    plan = {"plan": "door", "product": "test door, left", "features": [
        {"name": name, "description": f"joint {name}", "module": "door",
         "gap_mm": {"nominal": 5.0 if name == "sill" else 4.0, "tolerance": 0.3},
         "flush_mm": {"nominal": 0.0, "tolerance": 0.5},
         "source": f"sim:gapflush?gap={gap}&flush={flush}&frames=2&sweep=1", "marker": [0.1 + 0.15 * i, 0.5]}
        for i, (name, gap, flush) in enumerate(JOINTS)]}
    with open(os.path.join(folder, "door-plan.json"), "w") as f:
        json.dump(plan, f)
    with open(os.path.join(folder, "station.yaml"), "w") as f:
        f.write("plans: [door-plan.json]\nmodules:\n  - {name: door, measure: gapflush, source: 'sim:gapflush?frames=2'}\n")
    return os.path.join(folder, "station.yaml")


def post_json(station, path, body):
    return station.post(path, json.dumps(body).encode(), {"Content-Type": "application/json"})


def measure(station, inspection, feature=None):
    r = post_json(station, f"/api/inspections/{inspection}/measure", {"feature": feature} if feature else {})
    assert r.status == 201, r.body
    return r.json()


def feature(inspection, name):
    return next(f for f in inspection["features"] if f["name"] == name)


# The AQDEF K-fields this reader knows (Q-DAS ASCII transfer format, field table).
FIELDS = {"K0100": "characteristics in the file", "K1001": "part number", "K1002": "part description",
          "K2001": "characteristic number", "K2002": "characteristic description", "K2004": "characteristic type",
          "K2022": "decimal places", "K2101": "nominal value", "K2110": "lower specification limit",
          "K2111": "upper specification limit", "K2142": "unit", "K0001": "value", "K0004": "date/time",
          "K0008": "operator", "K0014": "part ident"}


def read_dfq(data):
    """Characteristics {index: {field: text}} and values {index: [{field: text}]}: a K0001/i opens a value of
    characteristic i; the other K00xx/i fields belong to the newest value of characteristic i."""
    text = data.decode("iso-8859-1")
    assert "\r\n" in text and not text.replace("\r\n", "").count("\n")
    characteristics, values, part, count = {}, {}, {}, None
    for line in text.split("\r\n"):
        if not line:
            continue
        key, _, value = line.partition(" ")
        field, _, index = key.partition("/")
        assert field in FIELDS, f"unknown field {field}"
        if field == "K0100":
            count = int(value)
        elif field.startswith("K1"):
            part[field] = value
        elif field.startswith("K2"):
            characteristics.setdefault(int(index), {})[field] = value
        elif field == "K0001":
            values.setdefault(int(index), []).append({"K0001": float(value)})
        else:
            values[int(index)][-1][field] = value
    assert count == len(characteristics)
    return part, characteristics, values


def test_a_whole_inspection_with_remeasure_skip_report_and_dfq(start_station, folder):
    station = start_station("--config", write_station(folder))
    plans = station.get("/api/plans").json()["plans"]
    assert [p["name"] for p in plans] == ["door"] and plans[0]["features"] == [j[0] for j in JOINTS]
    r = post_json(station, "/api/inspections", {"plan": "door", "part_id": "WVW ZZZ 1K Z 6W 000001", "operator": "anna"})
    assert r.status == 201, r.body
    inspection = r.json()
    id_ = inspection["id"]
    assert inspection["next"] == "a-top" and inspection["counts"]["todo"] == 6

    for name, gap, flush in JOINTS[:4]:
        inspection = measure(station, id_)
        current = feature(inspection, name)["current"]
        assert abs(current["values"]["gap_mm"] - gap) < 0.05 and abs(current["values"]["flush_mm"] - flush) < 0.05
        assert feature(inspection, name)["state"] == "pass"
    inspection = measure(station, id_)
    assert feature(inspection, "b-low")["state"] == "fail"
    # Re-measured: the first value stays, superseded.
    inspection = measure(station, id_, "b-low")
    again = feature(inspection, "b-low")
    assert len(again["superseded"]) == 1 and again["superseded"][0]["superseded_by"] == again["current"]["id"]
    assert post_json(station, f"/api/inspections/{id_}/skip", {"feature": "sill"}).status == 400  # no reason
    assert post_json(station, f"/api/inspections/{id_}/skip", {"feature": "sill", "reas": "x"}).status == 400
    assert post_json(station, f"/api/inspections/{id_}/measure", {"feature": "nope"}).status == 404
    r = post_json(station, f"/api/inspections/{id_}/skip", {"feature": "sill", "reason": "sealer on the sill"})
    assert r.status == 201, r.body
    inspection = r.json()
    assert inspection["complete"] and inspection["completed"]
    assert inspection["counts"] == {"todo": 0, "pass": 4, "fail": 1, "not_ok": 0, "skipped": 1}
    assert post_json(station, f"/api/inspections/{id_}/measure", {}).status == 409
    assert station.post(f"/api/inspections/{id_}/measure", b"feature=a-top",
                        {"Content-Type": "application/x-www-form-urlencoded"}).status == 415
    listed = station.get("/api/inspections?plan=door").json()["inspections"]
    assert [i["id"] for i in listed] == [id_] and listed[0]["counts"]["pass"] == 4

    report = station.get(f"/api/inspections/{id_}/report.html")
    assert report.status == 200 and report.headers["Content-Type"].startswith("text/html")
    html = report.body.decode()
    assert "WVW ZZZ 1K Z 6W 000001" in html and "anna" in html and 'data-overall="fail"' in html
    assert html.count("<tr class=") == 6 and 'class="fail" data-feature="b-low"' in html and "sealer on the sill" in html
    if shutil.which("chromium"):
        pdf = station.get(f"/api/inspections/{id_}/report.pdf", timeout=patience(120))
        assert pdf.status == 200, pdf.body[:200]
        assert pdf.body.startswith(b"%PDF") and pdf.headers["Content-Type"] == "application/pdf"

    dfq = station.get("/api/inspections.dfq?plan=door")
    assert dfq.status == 200
    part, characteristics, values = read_dfq(dfq.body)
    assert part == {"K1001": "door", "K1002": "test door, left"}
    assert len(characteristics) == 12  # gap and flush of six features
    by_number = {c["K2001"]: (i, c) for i, c in characteristics.items()}
    i, gap = by_number["b-low.gap"]
    assert float(gap["K2101"]) == 4.0 and float(gap["K2110"]) == 3.7 and float(gap["K2111"]) == 4.3 and gap["K2142"] == "mm"
    assert len(values[i]) == 1, "the superseded value was exported"
    assert abs(values[i][0]["K0001"] - again["current"]["values"]["gap_mm"]) < 1e-3
    assert values[i][0]["K0014"] == "WVW ZZZ 1K Z 6W 000001" and values[i][0]["K0008"] == "anna"
    day, time_ = values[i][0]["K0004"].split("/")
    assert len(day.split(".")) == 3 and len(time_.split(":")) == 3
    assert by_number["sill.gap"][0] not in values, "a skipped feature has a value"
    assert station.get("/api/inspections.dfq").status == 400
    assert station.get("/api/inspections.dfq?plan=roof").status == 404


def test_an_inspection_goes_on_after_sigkill(start_station, folder):
    config = write_station(folder)
    station = start_station("--config", config)
    id_ = post_json(station, "/api/inspections", {"plan": "door", "part_id": "P-17"}).json()["id"]
    acknowledged = [feature(measure(station, id_), name)["current"]["id"] for name in ("a-top", "a-mid")]
    station.kill()
    restarted = start_station("--config", config)
    inspection = restarted.get(f"/api/inspections/{id_}").json()
    assert [feature(inspection, n)["current"]["id"] for n in ("a-top", "a-mid")] == acknowledged
    assert inspection["next"] == "a-low"
    for _ in range(4):
        inspection = measure(restarted, id_)
    assert inspection["complete"] and inspection["counts"]["fail"] == 1


def test_plans_are_checked_when_uploaded(start_station, folder):
    station = start_station("--config", write_station(folder))
    bad = station.post("/api/plans", b"plan: hood\nfeatures:\n  - {name: a, module: door, gap_mm: {nominal: 4, tolerance: 0.3}, colour: red}\n",
                       {"Content-Type": "application/yaml"})
    assert bad.status == 400 and "features[0]: unknown key 'colour'" in bad.json()["error"]
    good = station.post("/api/plans", b"plan: hood\nfeatures:\n  - {name: a, module: door, gap_mm: {nominal: 4, tolerance: 0.3}}\n",
                        {"Content-Type": "application/yaml"})
    assert good.status == 201, good.body
    assert {p["name"] for p in station.get("/api/plans").json()["plans"]} == {"door", "hood"}
    assert post_json(station, "/api/inspections", {"plan": "roof", "part_id": "x"}).status == 404
    assert post_json(station, "/api/inspections", {"plan": "door"}).status == 400


def test_inspection_steps_go_to_mqtt(start_station, folder, mosquitto):
    from test_station_mqtt import read_persistent, register_persistent_subscriber
    config = write_station(folder)
    with open(config) as f:
        text = f.read()
    with open(config, "w") as f:
        f.write("station: insp\n" + text)
    # Subscribed before the station starts: the broker keeps what comes for it (QoS 1).
    register_persistent_subscriber(mosquitto.port, "monosl/insp/inspection")
    station = start_station("--config", config, "--mqtt", f"127.0.0.1:{mosquitto.port}")
    id_ = post_json(station, "/api/inspections", {"plan": "door", "part_id": "P-9"}).json()["id"]
    measure(station, id_)
    got = read_persistent(mosquitto.port, "monosl/insp/inspection", 2)
    assert [topic for topic, _ in got] == ["monosl/insp/inspection"] * 2
    assert got[0][1] == {"id": id_, "plan": "door", "part_id": "P-9", "started": True}
    assert got[1][1]["feature"] == "a-top" and got[1][1]["state"] == "pass" and got[1][1]["complete"] is False


def test_beyond_localhost_inspections_and_plans_need_the_token(start_station, folder):
    token = "test-token-0123456789abcdef"
    with open(os.path.join(folder, "token"), "w") as f:
        f.write(token + "\n")
    station = start_station("--config", write_station(folder), "--listen", "0.0.0.0", "--token-file", os.path.join(folder, "token"))
    body = json.dumps({"plan": "door", "part_id": "P-1"}).encode()
    assert station.post("/api/inspections", body, {"Content-Type": "application/json"}).status == 401
    assert station.post("/api/plans", b"plan: x\n", {"Content-Type": "application/yaml"}).status == 401
    started = station.post("/api/inspections", body, {"Content-Type": "application/json", "Authorization": f"Bearer {token}"})
    assert started.status == 201
    id_ = started.json()["id"]
    assert station.post(f"/api/inspections/{id_}/skip", b'{"reason": "x"}', {"Content-Type": "application/json"}).status == 401
    assert station.get(f"/api/inspections/{id_}").status == 200  # reading needs no token
    assert station.get(f"/api/inspections/{id_}").json()["counts"]["todo"] == 6
    assert station.put("/api/inspections", b"{}").status == 405
