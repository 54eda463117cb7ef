"""Access: a token beyond localhost, size limits, paths that stay in the
station, uploads checked before decoding, malformed requests; the server
stays up through all of them."""
import http.client
import json
import os
import select
import signal
import socket
import sqlite3
import subprocess
import time
import urllib.parse

import cv2
import numpy as np
import pytest

from conftest import MONOSL, free_port, patience, request, simulate

TOKEN = "test-token-0123456789abcdef"


@pytest.fixture
def guarded(start_station, folder):
    """The demo station listening on every address, with a token file."""
    token_file = os.path.join(folder, "token")
    with open(token_file, "w") as f:
        f.write(TOKEN + "\n")
    return start_station("--demo", "--listen", "0.0.0.0", "--token-file", token_file)


def raw_get(station, path):
    """GET with the path sent exactly as given (no client-side clean-up of ../)."""
    parts = urllib.parse.urlsplit(station.url)
    connection = http.client.HTTPConnection(parts.hostname, parts.port, timeout=patience(30))
    connection.putrequest("GET", path, skip_accept_encoding=True)
    connection.endheaders()
    response = connection.getresponse()
    body = response.read()
    connection.close()
    return response.status, body


def test_beyond_localhost_the_token_is_required_to_change_anything(guarded):
    assert guarded.post("/api/modules/door/measure").status == 401
    assert guarded.post("/api/modules/door/measure", headers={"Authorization": "Bearer wrong-token-0123456789"}).status == 401
    body = json.dumps({"gap_mm": {"nominal": 1, "tolerance": 1}}).encode()
    assert guarded.put("/api/modules/door/tolerances", body).status == 401
    refused = guarded.post("/api/modules/door/measure")
    assert refused.headers.get("WWW-Authenticate", "").startswith("Bearer"), refused.headers
    ok = guarded.post("/api/modules/door/measure", headers={"Authorization": f"Bearer {TOKEN}"})
    assert ok.status == 201, ok.body
    # The scheme's name is not case-sensitive (RFC 7235).
    assert guarded.post("/api/modules/door/measure", headers={"Authorization": f"bearer {TOKEN}"}).status == 201
    assert guarded.get("/api/results?module=door").status == 200  # reading needs no token
    assert guarded.get("/api/modules").json()[0]["tolerances"]["gap_mm"]["nominal"] == 4.0  # the refused change did not happen


def test_listening_beyond_localhost_without_a_token_is_refused(folder):
    r = subprocess.run([MONOSL, "serve", "--demo", "--listen", "0.0.0.0", "--port", "0", "--data", os.path.join(folder, "d")],
                       capture_output=True, text=True, timeout=patience(60))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "needs --token-file" in lines[0], r.stderr


def test_bad_arguments_get_one_line_and_exit_2(folder):
    with open(os.path.join(folder, "bad.yaml"), "w") as f:
        f.write("modules:\n  - {name: door, measure: height, source: 'sim:plane'}\n")
    for args, message in [
        (["--demo", "--config", "bad.yaml"], "give --config station.yaml, or --demo"),
        ([], "give --config station.yaml, or --demo"),
        (["--config", "bad.yaml"], "must be gapflush, surface or slip, got 'height'"),
        (["--config", "missing.yaml"], "missing.yaml"),
        (["--demo", "--mqtt", "nohost"], "--mqtt must be host:port"),
        (["--demo", "--token-file", "bad.yaml"], "at least 16 characters"),
        (["--demo", "--keep-frames-mb", "-1"], "keep_frames_mb must be 0…1e+06 MB, got -1"),
    ]:
        r = subprocess.run([MONOSL, "serve", "--port", "0", "--data", "d", *args], cwd=folder, capture_output=True, text=True,
                           timeout=patience(60))
        assert r.returncode == 2, (args, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and message in lines[0], (args, r.stderr)


def test_a_port_in_use_is_a_clear_error(folder):
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        r = subprocess.run([MONOSL, "serve", "--demo", "--port", str(port), "--data", os.path.join(folder, "d")], capture_output=True,
                           text=True, timeout=patience(60))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"monosl: error: cannot listen on 127.0.0.1:{port}: port {port} is in use"), lines


def test_a_second_station_on_the_same_port_refuses_to_start(start_station, folder):
    port = free_port()
    first = start_station("--demo", port=port)
    second = os.path.join(folder, "second")
    os.makedirs(second)
    r = subprocess.run([MONOSL, "serve", "--demo", "--port", str(port), "--data", os.path.join(second, "data")], cwd=second,
                       capture_output=True, text=True, timeout=patience(60))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and f"port {port} is in use" in lines[0], r.stderr
    # Every request reaches the first station: its store is the only one.
    ids = [first.post("/api/modules/door/measure").json()["id"] for _ in range(3)]
    with sqlite3.connect(os.path.join(second, "data", "results.sqlite")) as db:
        assert db.execute("SELECT count(*) FROM results").fetchone()[0] == 0
    for id_ in ids:
        assert first.get(f"/api/results/{id_}").status == 200


def test_a_burst_of_clients_is_queued_not_dropped(demo):
    """With the station paused, the kernel completes each connection into the listening
    socket's backlog; one of 5 would drop the rest, each retried a second or more later."""
    port = int(demo.url.rsplit(":", 1)[1])
    os.kill(demo.process.pid, signal.SIGSTOP)
    clients = []
    try:
        for _ in range(100):
            c = socket.socket()
            c.setblocking(False)
            c.connect_ex(("127.0.0.1", port))
            clients.append(c)
        pending, deadline = set(clients), time.time() + patience(5)
        while pending and time.time() < deadline:
            _, writable, _ = select.select([], list(pending), [], 0.1)
            pending -= {c for c in writable if c.getsockopt(socket.SOL_SOCKET, socket.SO_ERROR) == 0}
        assert not pending, f"{len(pending)} of 100 connections not accepted into the backlog"
    finally:
        for c in clients:
            c.close()
        os.kill(demo.process.pid, signal.SIGCONT)
    assert demo.get("/api/station").status == 200


def test_malformed_and_oversized_requests_get_4xx_and_the_server_stays_up(start_station, folder):
    with open(os.path.join(folder, "station.yaml"), "w") as f:
        f.write("max_upload_mb: 1\nmodules:\n  - {name: door, measure: gapflush, source: 'sim:gapflush'}\n")
    station = start_station("--config", os.path.join(folder, "station.yaml"))
    png = {"Content-Type": "image/png"}
    cases = [
        (station.post("/api/modules/door/measure", os.urandom(2_000_000), png), 413),
        (station.post("/api/modules/door/measure", b"GIF89a" + bytes(100), {"Content-Type": "image/gif"}), 415),
        (station.post("/api/modules/door/measure", b"not an image", png), 415),
        (station.post("/api/modules/door/measure", b"\x89PNG", {"Content-Type": "application/octet-stream"}), 415),
        # A PNG whose header claims 100000 × 100000 pixels: refused before decoding.
        (station.post("/api/modules/door/measure", cv2.imencode(".png", np.zeros((8, 8), np.uint8))[1].tobytes()[:16] +
                      (100000).to_bytes(4, "big") * 2 + bytes(20), png), 415),
        # A real image of the wrong size for the sensor.
        (station.post("/api/modules/door/measure", cv2.imencode(".png", np.zeros((60, 80), np.uint8))[1].tobytes(), png), 422),
        (station.post("/api/modules/roof/measure"), 404),
        (station.post("/api/modules/../measure"), 404),
        (station.put("/api/modules/door/tolerances", b"{\"gap_mm\": {\"nominal\": 4,"), 400),
        (station.put("/api/modules/door/tolerances", b"{\"gap_mm\": {\"nominal\": 4, \"nominal\": 5, \"tolerance\": 1}}"), 400),
        (station.put("/api/modules/door/tolerances", b"{\"gap_mm\": {\"nominal\": \"4\", \"tolerance\": 1}}"), 400),
        (station.put("/api/modules/door/tolerances", b"{\"slip_mm\": {\"nominal\": 0, \"tolerance\": 1}}"), 400),
        (station.put("/api/modules/door/tolerances", b"[]"), 400),
        (station.get("/api/results/abc"), 404),
        (station.get("/api/results/99999999999999999999"), 404),
        (station.get("/api/nothing"), 404),
    ]
    for i, (response, status) in enumerate(cases):
        assert response.status == status, (i, response.status, response.body)
        assert response.json()["error"], i
    for path in ["/assets/../../../../etc/passwd", "/assets/..%2f..%2f..%2fetc%2fpasswd", "/../../etc/passwd",
                 "/api/results/1/../../../etc/passwd", "/assets/%2e%2e/%2e%2e/etc/passwd", "/assets/..\\..\\etc\\passwd"]:
        status, body = raw_get(station, path)
        assert 400 <= status < 500, (path, status)
        assert b"root:" not in body, path
    assert station.get("/api/station").status == 200
    assert station.process.poll() is None


def raw_exchange(station, head, body=b"", timeout=patience(30)):
    """Sends `head` (and `body`) on a connection of its own; returns the answer's head and as much
    of its body as its Content-Length declares (a body may arrive in a later segment than the head)."""
    parts = urllib.parse.urlsplit(station.url)
    with socket.create_connection((parts.hostname, parts.port), timeout=timeout) as s:
        s.sendall(head + body)
        answer = b""
        while not answer_complete(answer):
            chunk = s.recv(65536)
            if not chunk:
                break
            answer += chunk
        return answer


def answer_complete(answer):
    """True once `answer` holds a whole head and the body its Content-Length declares."""
    if b"\r\n\r\n" not in answer:
        return False
    head, body = answer.split(b"\r\n\r\n", 1)
    for line in head.split(b"\r\n")[1:]:
        name, _, value = line.partition(b":")
        if name.strip().lower() == b"content-length":
            return len(body) >= int(value.strip())
    return True


def test_a_body_declared_too_large_is_refused_before_it_is_sent(demo):
    head = (b"POST /api/modules/door/measure HTTP/1.1\r\nHost: x\r\nContent-Type: image/png\r\n"
            b"Content-Length: 100000000000\r\n\r\n")
    # No byte of the body is sent: the answer must not wait for it (the read timeout is 5 s).
    answer = raw_exchange(demo, head, timeout=patience(3))
    assert answer.startswith(b"HTTP/1.1 413"), answer[:200]
    assert b"more than max_upload_mb allows" in answer or b"Connection: close" in answer


def test_an_upload_that_does_not_say_it_is_an_image_is_told_so(demo, folder):
    png = open(os.path.join(simulate(folder, "gapflush"), "image.png"), "rb").read()
    for head in [b"POST /api/modules/door/measure HTTP/1.1\r\nHost: x\r\n",
                 b"POST /api/modules/door/measure HTTP/1.1\r\nHost: x\r\nContent-Type: application/x-www-form-urlencoded\r\n"]:
        answer = raw_exchange(demo, head + f"Content-Length: {len(png)}\r\n\r\n".encode(), png)
        assert answer.startswith(b"HTTP/1.1 415"), answer[:300]
        body = answer.split(b"\r\n\r\n", 1)[1]
        assert b"Content-Type image/png" in answer and b"too large" not in body
    # An empty body still measures from the module's source.
    assert demo.post("/api/modules/door/measure", b"", {"Content-Type": "application/x-www-form-urlencoded"}).status == 201


def test_a_request_of_the_wrong_method_is_405(demo):
    for method, path, allowed in [("POST", "/api/results", "GET"), ("DELETE", "/api/results/1", "GET"), ("GET", "/api/modules/door/measure", "POST"),
                                  ("POST", "/api/modules/door/tolerances", "PUT"), ("PUT", "/metrics", "GET")]:
        r = request(demo.url + path, method, b"" if method != "GET" else None)
        assert r.status == 405, (method, path, r.status, r.body)
        assert allowed in r.headers["Allow"] and r.json()["error"]
    assert demo.get("/api/nothing").status == 404


def test_held_connections_do_not_starve_the_others(demo):
    """Event streams, stalled uploads and idle connections, each more than a fixed pool of 64 threads;
    the station still answers every other request, and refuses streams beyond its limit at once."""
    parts = urllib.parse.urlsplit(demo.url)
    held = []
    try:
        streams, refused = 0, 0
        for _ in range(140):
            s = socket.create_connection((parts.hostname, parts.port), timeout=patience(30))
            s.sendall(b"GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n")
            head = b""
            while b"\r\n" not in head:  # the status line, however the answer is segmented
                chunk = s.recv(4096)
                if not chunk:
                    break
                head += chunk
            streams += head.startswith(b"HTTP/1.1 200")
            refused += head.startswith(b"HTTP/1.1 503")
            held.append(s)
        assert streams == 128 and refused == 12, (streams, refused)
        for _ in range(70):  # uploads that stop after their headers
            s = socket.create_connection((parts.hostname, parts.port), timeout=patience(30))
            s.sendall(b"POST /api/modules/door/measure HTTP/1.1\r\nHost: x\r\nContent-Type: image/png\r\nContent-Length: 100000\r\n\r\n\x89PNG")
            held.append(s)
        for _ in range(70):  # connections that never say anything
            held.append(socket.create_connection((parts.hostname, parts.port), timeout=patience(30)))
        for _ in range(5):
            r = request(demo.url + "/api/station", timeout=patience(10))
            assert r.status == 200
        assert demo.post("/api/modules/door/measure").status == 201
    finally:
        for s in held:
            s.close()

