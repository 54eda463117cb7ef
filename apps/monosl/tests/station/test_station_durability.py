"""Nothing lost: a client measures continuously while the server is killed
with SIGKILL at a random moment, five times. After each restart every
result the API acknowledged is in the store, and the store passes an
integrity check."""
import os
import random
import sqlite3
import threading
import time

from conftest import patience, request


def test_every_acknowledged_result_survives_sigkill(start_station, folder):
    with open(os.path.join(folder, "station.yaml"), "w") as f:
        # The small simulated slip sensor measures quickly, so many results are in flight.
        f.write("modules:\n  - {name: gripper, measure: slip, sensor: slip, source: 'sim:slip_sequence?sensor=slip'}\n"
                "  - {name: door, measure: gapflush, source: 'sim:gapflush?frames=3'}\n")
    config = os.path.join(folder, "station.yaml")
    store = os.path.join(folder, "data", "results.sqlite")
    rng = random.Random(20261216)
    acknowledged = {}
    for round_ in range(5):
        station = start_station("--config", config)
        stop = threading.Event()

        def client(module):
            while not stop.is_set():
                try:
                    r = request(station.url + f"/api/modules/{module}/measure", "POST", timeout=patience(10))
                except OSError:
                    return  # the server is gone
                if r.status == 201:
                    result = r.json()
                    acknowledged[result["id"]] = (result["module"], result["result"])

        clients = [threading.Thread(target=client, args=(m,)) for m in ("gripper", "gripper", "door")]
        before = len(acknowledged)
        for c in clients:
            c.start()
        # Killed at a random moment once results are flowing.
        deadline = time.time() + patience(30)
        while len(acknowledged) < before + 2 and time.time() < deadline:
            time.sleep(0.05)
        time.sleep(rng.uniform(0.0, 2.0))
        station.kill()
        stop.set()
        for c in clients:
            c.join(patience(30))
        with sqlite3.connect(store) as db:
            assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        restarted = start_station("--config", config)
        for id_, (module, result) in acknowledged.items():
            r = restarted.get(f"/api/results/{id_}")
            assert r.status == 200, f"round {round_}: result {id_} acknowledged but not stored"
            assert r.json()["module"] == module and r.json()["result"] == result
        restarted.stop()
    assert len(acknowledged) >= 10  # the kills came while results were being made
