"""Stations sharing one PostgreSQL database, as on a plant's: each sees only
its own results, Cp/Cpk and overlays; two of one name cannot run at once;
and a database outage is told apart from a source's failure."""
import os
import subprocess
import time

from conftest import MONOSL, patience


def line_station(start_station, folder, name, db):
    """A station of one request-triggered door module, in a folder of its own."""
    own = os.path.join(folder, name)
    os.makedirs(own, exist_ok=True)
    config = os.path.join(own, "station.yaml")
    with open(config, "w") as f:
        f.write(f"station: {name}\nmodules:\n"
                "  - {name: door, measure: gapflush, source: 'sim:gapflush?gap=4.1&flush=0.3&frames=4&sweep=2', "
                "tolerances: {gap_mm: {nominal: 4.0, tolerance: 0.2}}}\n")
    return start_station("--config", config, "--db", db, where=own)


def test_stations_on_one_database_each_see_their_own_results(start_station, folder, postgres):
    line3 = line_station(start_station, folder, "line3", postgres)
    line4 = line_station(start_station, folder, "line4", postgres)
    mine = [line3.post("/api/modules/door/measure").json() for _ in range(2)]
    band = b'{"gap_mm": {"nominal": 5.0, "tolerance": 0.1}}'
    assert line4.put("/api/modules/door/tolerances", band, {"Content-Type": "application/json"}).status == 200
    theirs = line4.post("/api/modules/door/measure").json()
    assert theirs["verdict"] == "fail" and all(r["verdict"] == "pass" for r in mine)
    # line3's list, page, capability and overlays are line3's alone.
    assert [r["id"] for r in line3.get("/api/results?module=door").json()["results"]] == [r["id"] for r in mine[::-1]]
    assert [r["id"] for r in line3.get("/api/results?after=0").json()["results"]] == [r["id"] for r in mine]
    assert line3.get(f"/api/results/{theirs['id']}").status == 404
    assert line3.get(f"/api/results/{theirs['id']}/overlay.jpg").status == 404
    assert line3.get("/api/station").json()["results"] == 2
    door = {m["name"]: m for m in line3.get("/api/modules").json()}["door"]
    assert door["capability"]["gap_mm"]["count"] == 2
    assert door["last_result"]["id"] == mine[-1]["id"]
    assert door["tolerances"]["gap_mm"]["nominal"] == 4.0  # line4's change is line4's
    assert line3.get("/api/results.csv").body.decode().count("\r\n") == 3  # the header and line3's two
    assert [r["id"] for r in line4.get("/api/results").json()["results"]] == [theirs["id"]]
    assert all(line3.get(r["overlay"]).status == 200 for r in mine)
    assert line4.get(theirs["overlay"]).status == 200
    assert mine[0]["station"] == "line3" and theirs["station"] == "line4"


def test_a_second_station_of_the_same_name_on_one_database_is_refused(start_station, folder, postgres):
    line_station(start_station, folder, "line3", postgres)
    other = os.path.join(folder, "again")
    os.makedirs(other)
    config = os.path.join(other, "station.yaml")
    with open(config, "w") as f:
        f.write("station: line3\nmodules:\n  - {name: door, measure: gapflush, source: 'sim:gapflush'}\n")
    r = subprocess.run([MONOSL, "serve", "--config", config, "--db", postgres, "--port", "0", "--data", os.path.join(other, "data")],
                       capture_output=True, text=True, timeout=patience(60))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "a station named 'line3' already runs on this database" in lines[0], r.stderr


def test_a_database_outage_is_a_store_error_not_a_source_error(start_station, folder, postgres):
    own = os.path.join(folder, "line5")
    os.makedirs(own)
    config = os.path.join(own, "station.yaml")
    with open(config, "w") as f:
        f.write("station: line5\nmodules:\n  - {name: gripper, measure: slip, sensor: slip, source: 'sim:slip_sequence?sensor=slip', "
                "trigger: continuous}\n")
    station = start_station("--config", config, "--db", postgres)

    def counter(name):
        for line in station.get("/metrics").body.decode().splitlines():
            if line.startswith(f'{name}{{module="gripper"}}'):
                return float(line.split()[-1])
        return 0.0

    def wait_for(condition):
        deadline = time.time() + patience(60)
        while time.time() < deadline and not condition():
            time.sleep(0.2)
        assert condition()

    wait_for(lambda: station.get("/api/station").json()["results"] >= 1)
    postgres.stop()
    wait_for(lambda: counter("monosl_store_errors_total") >= 1)
    measured = station.post("/api/modules/gripper/measure")
    assert measured.status == 503 and "postgresql://" in measured.json()["error"], measured.body
    assert counter("monosl_source_errors_total") == 0
    postgres.start()
    # The store connects again by itself; results flow again.
    before = counter("monosl_store_errors_total")
    wait_for(lambda: station.post("/api/modules/gripper/measure").status == 201)
    assert counter("monosl_source_errors_total") == 0 and counter("monosl_store_errors_total") >= before
