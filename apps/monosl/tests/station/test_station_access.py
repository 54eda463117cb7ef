"""Access: a token beyond localhost, size limits, paths that stay in the
station, uploads checked before decoding, malformed requests; the server
stays up through all of them."""
import http.client
import json
import os
import socket
import subprocess
import urllib.parse

import cv2
import numpy as np
import pytest

from conftest import MONOSL, patience, request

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
    ok = guarded.post("/api/modules/door/measure", headers={"Authorization": f"Bearer {TOKEN}"})
    assert ok.status == 201, ok.body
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
    assert r.stderr.strip().splitlines() == [f"monosl: error: cannot listen on 127.0.0.1:{port} (in use, or not an address of this computer)"]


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
