"""The plant bus: every result published with QoS 1 to
monosl/<station>/<module>/result, a retained status per module and for the
station, results made while the broker is away delivered when it is back,
whichever of the two starts first."""
import json
import os
import subprocess
import time

from conftest import Mosquitto, free_port, patience


# How long a subscriber waits for its messages (it leaves as soon as they are all in): the
# station's start and four measurements.
PATIENCE_S = patience(150)


def subscribe(port, topic, count, timeout=PATIENCE_S, *options):
    """A mosquitto_sub receiving `count` messages (QoS 1); returns the process."""
    return subprocess.Popen(["mosquitto_sub", "-h", "127.0.0.1", "-p", str(port), "-q", "1", "-v", "-t", topic, "-C", str(count),
                             "-W", str(int(timeout)), *options], stdout=subprocess.PIPE, text=True)


def messages(subscriber):
    out, _ = subscriber.communicate(timeout=PATIENCE_S + 60)
    pairs = [line.split(" ", 1) for line in out.splitlines() if line]
    return [(topic, json.loads(payload)) for topic, payload in pairs]


def station_state(port, timeout=PATIENCE_S):
    """The retained station status on the broker: waits until there is one."""
    status = messages(subscribe(port, "monosl/demo/status", 1, timeout))
    return status[0][1]["state"] if status else None


def wait_online(port):
    """Until the station's retained "online" is on the broker (it connects in the background)."""
    deadline = time.time() + PATIENCE_S
    while time.time() < deadline:
        if station_state(port) == "online":
            return
        time.sleep(0.1)
    raise AssertionError("the station never said it is online")


def register_persistent_subscriber(port, topic):
    """A subscriber session the broker keeps while the subscriber is away: messages for it
    are queued from the moment anyone publishes, whenever the subscriber comes to read them."""
    subprocess.run(["mosquitto_sub", "-h", "127.0.0.1", "-p", str(port), "-c", "-i", "test-reader", "-q", "1", "-t", topic, "-E"],
                   check=True, timeout=patience(30))


def read_persistent(port, topic, count):
    return messages(subscribe(port, topic, count, PATIENCE_S, "-c", "-i", "test-reader"))


def test_each_result_is_published_and_the_status_retained(start_station, mosquitto):
    # Subscribed before the station starts (the broker confirms it), so no result can go by unread.
    register_persistent_subscriber(mosquitto.port, "monosl/demo/door/result")
    station = start_station("--demo", "--mqtt", f"127.0.0.1:{mosquitto.port}")
    wait_online(mosquitto.port)
    ids = [station.post("/api/modules/door/measure").json()["id"] for _ in range(4)]
    received = read_persistent(mosquitto.port, "monosl/demo/door/result", 4)
    assert [m["id"] for _, m in received] == ids
    assert all(topic == "monosl/demo/door/result" for topic, _ in received)
    assert all(m["status"] == "ok" and abs(m["values"]["gap_mm"] - 4.1) < 0.05 for _, m in received)
    # A subscriber arriving later gets each module's retained status at once.
    status = messages(subscribe(mosquitto.port, "monosl/demo/+/status", 3))
    assert sorted(m["module"] for _, m in status) == ["door", "gripper", "panel"]


def test_results_made_while_the_broker_is_away_arrive_when_it_is_back(start_station, folder):
    keep = os.path.join(folder, "broker")
    os.makedirs(keep)
    broker = Mosquitto(folder, keep=keep)
    register_persistent_subscriber(broker.port, "monosl/demo/door/result")
    station = start_station("--demo", "--mqtt", f"127.0.0.1:{broker.port}")
    wait_online(broker.port)
    broker.stop()
    ids = [station.post("/api/modules/door/measure").json()["id"] for _ in range(2)]
    broker = Mosquitto(folder, broker.port, keep=keep)
    try:
        assert [m["id"] for _, m in read_persistent(broker.port, "monosl/demo/door/result", 2)] == ids
    finally:
        broker.stop()


def test_a_station_started_before_its_broker_connects_when_it_comes(start_station, folder):
    """After a power cut the station may boot before the broker: it must find it when it comes."""
    keep = os.path.join(folder, "broker")
    os.makedirs(keep)
    port = free_port()
    broker = Mosquitto(folder, port, keep=keep)
    register_persistent_subscriber(port, "monosl/demo/door/result")
    broker.stop()
    station = start_station("--demo", "--mqtt", f"127.0.0.1:{port}")
    ids = [station.post("/api/modules/door/measure").json()["id"] for _ in range(2)]
    broker = Mosquitto(folder, port, keep=keep)
    try:
        assert [m["id"] for _, m in read_persistent(port, "monosl/demo/door/result", 2)] == ids
        wait_online(port)
        ids.append(station.post("/api/modules/door/measure").json()["id"])
        assert [m["id"] for _, m in read_persistent(port, "monosl/demo/door/result", 1)] == ids[2:]
    finally:
        broker.stop()


def test_the_retained_status_says_offline_after_a_stop_and_online_after_a_broker_restart(start_station, mosquitto, folder):
    station = start_station("--demo", "--mqtt", f"127.0.0.1:{mosquitto.port}")
    wait_online(mosquitto.port)
    # The broker restarts and forgets every retained message: the station says again what it is.
    mosquitto.stop()
    broker = Mosquitto(folder, mosquitto.port)
    try:
        wait_online(broker.port)
        status = messages(subscribe(broker.port, "monosl/demo/+/status", 3))
        assert sorted(m["module"] for _, m in status) == ["door", "gripper", "panel"]
        # SIGTERM: a goodbye, so the broker's will is not sent; the station says offline itself.
        assert station.stop() == 0
        assert station_state(broker.port) == "offline"
    finally:
        broker.stop()
