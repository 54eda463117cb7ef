"""The plant bus: every result published with QoS 1 to
monosl/<station>/<module>/result, a retained status per module, and results
made while the broker is away delivered when it is back."""
import json
import os
import subprocess
import time

from conftest import Mosquitto, patience


# How long a subscriber waits for its messages (it leaves as soon as they are all in): the
# station's start and four measurements.
PATIENCE_S = patience(150)


def subscribe(port, topic, count, timeout=PATIENCE_S):
    """A mosquitto_sub receiving `count` messages (QoS 1); returns the process."""
    return subprocess.Popen(["mosquitto_sub", "-h", "127.0.0.1", "-p", str(port), "-q", "1", "-v", "-t", topic, "-C", str(count),
                             "-W", str(timeout)], stdout=subprocess.PIPE, text=True)


def messages(subscriber):
    out, _ = subscriber.communicate(timeout=PATIENCE_S + 60)
    pairs = [line.split(" ", 1) for line in out.splitlines() if line]
    return [(topic, json.loads(payload)) for topic, payload in pairs]


def wait_connected(port):
    """Until the station's retained "online" is on the broker (it connects in the background)."""
    status = messages(subscribe(port, "monosl/demo/status", 1))
    assert status and status[0][1]["state"] == "online"


def test_each_result_is_published_and_the_status_retained(start_station, mosquitto):
    results = subscribe(mosquitto.port, "monosl/demo/door/result", 4)
    time.sleep(0.3)
    station = start_station("--demo", "--mqtt", f"127.0.0.1:{mosquitto.port}")
    wait_connected(mosquitto.port)
    ids = [station.post("/api/modules/door/measure").json()["id"] for _ in range(4)]
    received = messages(results)
    assert [m["id"] for _, m in received] == ids
    assert all(topic == "monosl/demo/door/result" for topic, _ in received)
    assert all(m["status"] == "ok" and abs(m["values"]["gap_mm"] - 4.1) < 0.05 for _, m in received)
    # A subscriber arriving later gets each module's retained status at once.
    status = messages(subscribe(mosquitto.port, "monosl/demo/+/status", 3))
    assert sorted(m["module"] for _, m in status) == ["door", "gripper", "panel"]


def test_results_made_while_the_broker_is_away_arrive_when_it_is_back(start_station, mosquitto, folder):
    station = start_station("--demo", "--mqtt", f"127.0.0.1:{mosquitto.port}")
    wait_connected(mosquitto.port)
    mosquitto.stop()
    ids = [station.post("/api/modules/door/measure").json()["id"] for _ in range(2)]
    broker = Mosquitto(folder, mosquitto.port)
    try:
        results = subscribe(broker.port, "monosl/demo/door/result", 2)
        received = messages(results)
        assert [m["id"] for _, m in received] == ids
    finally:
        broker.stop()
