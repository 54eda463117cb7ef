"""Helpers for the station's end-to-end tests: a `monosl serve` started in a
temporary folder on a free port, and the servers it talks to (mosquitto,
PostgreSQL), each started and stopped by the test that needs it."""
import functools
import json
import os
import pwd
import re
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import urllib.error
import urllib.request

import pytest

MONOSL = os.environ.get("MONOSL", "monosl")
# The program that renders the tests' simulated frames (apps/monosl/tests/lib.sh says why it may differ).
SIMULATOR = os.environ.get("MONOSL_TEST_SIMULATOR") or MONOSL
PG_BIN = "/usr/lib/postgresql/15/bin"
# A sanitized build runs several times slower: CMake sets MONOSL_TEST_TIME_SCALE, and
# every wait for something to happen is that many times longer.
TIME_SCALE = float(os.environ.get("MONOSL_TEST_TIME_SCALE", "1"))


def patience(seconds):
    """How long to wait for what takes at most `seconds` in a normal build."""
    return seconds * TIME_SCALE


@functools.lru_cache(maxsize=None)
def built_with():
    """The optional parts this monosl has, as `monosl --version` names them ("PostgreSQL", "MQTT", …)."""
    version = subprocess.run([MONOSL, "--version"], capture_output=True, text=True, check=True).stdout
    line = next(line for line in version.splitlines() if line.startswith("built with: "))
    return line[len("built with: "):].split(", ")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Response:
    def __init__(self, status, body, headers):
        self.status, self.body, self.headers = status, body, headers

    def json(self):
        return json.loads(self.body)


def request(url, method="GET", body=None, headers=None, timeout=patience(60)):
    """The response, whatever its status (no exception for 4xx/5xx)."""
    data = body if body is not None else (b"" if method in ("POST", "PUT") else None)
    req = urllib.request.Request(url, data=data, method=method, headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return Response(r.status, r.read(), dict(r.headers))
    except urllib.error.HTTPError as e:
        return Response(e.code, e.read(), dict(e.headers))


class Station:
    """`monosl serve` running in a folder; stopped (or killed) by the test."""

    def __init__(self, folder, args, port=0):
        self.folder, self.args = folder, args
        self.log = open(os.path.join(folder, "serve.log"), "ab")
        self.process = subprocess.Popen([MONOSL, "serve", "--port", str(port), "--data", os.path.join(folder, "data"), *args],
                                        cwd=folder, stdout=subprocess.PIPE, stderr=self.log)
        self.url = None
        self.banner = []  # what it printed up to its address
        deadline = time.time() + patience(60)
        while time.time() < deadline:
            line = self.process.stdout.readline().decode()
            if not line:
                break
            self.banner.append(line.rstrip("\n"))
            found = re.search(r"open (http://\S+?)/?$", line.strip())
            if found:
                self.url = found.group(1).replace("0.0.0.0", "127.0.0.1")
                break
        if not self.url:
            self.process.kill()
            self.log.close()
            raise RuntimeError("monosl serve did not start: " + open(os.path.join(folder, "serve.log")).read())

    def get(self, path, **kw):
        return request(self.url + path, **kw)

    def post(self, path, body=None, headers=None, **kw):
        return request(self.url + path, "POST", body, headers, **kw)

    def put(self, path, body, headers=None):
        return request(self.url + path, "PUT", body, headers)

    def stop(self):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=patience(30))
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        self.log.close()
        return self.process.returncode

    def kill(self):
        self.process.kill()
        self.process.wait()
        self.log.close()


@pytest.fixture
def folder():
    path = tempfile.mkdtemp(prefix="monosl-station-")
    yield path
    shutil.rmtree(path, ignore_errors=True)


@pytest.fixture
def start_station(folder):
    started = []

    def start(*args, port=0, where=None):
        """`where`: a folder of its own for the station's data and log (default: the test's)."""
        s = Station(where or folder, list(args), port)
        started.append(s)
        return s

    yield start
    for s in started:
        if s.process.poll() is None:
            s.stop()


@pytest.fixture
def demo(start_station):
    return start_station("--demo")


def simulate(folder, scene, *args):
    """Renders a built-in scene into a folder of its own; returns that folder."""
    out = os.path.join(folder, scene + "-" + str(len(os.listdir(folder))))
    subprocess.run([SIMULATOR, "simulate", scene, *args, "-o", out], check=True, capture_output=True)
    return out


class Mosquitto:
    """A broker on loopback; with `keep` it keeps its sessions and retained messages
    in that folder across a restart (saved when it stops)."""

    def __init__(self, folder, port=None, keep=None):
        self.port = port or free_port()
        config = os.path.join(folder, f"mosquitto-{self.port}.conf")
        with open(config, "w") as f:
            f.write(f"listener {self.port} 127.0.0.1\nallow_anonymous true\n")
            f.write(f"persistence true\npersistence_location {keep}/\n" if keep else "persistence false\n")
        self.process = subprocess.Popen(["mosquitto", "-c", config], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.time() + 10
        while time.time() < deadline:
            try:
                socket.create_connection(("127.0.0.1", self.port), timeout=0.2).close()
                return
            except OSError:
                time.sleep(0.05)
        raise RuntimeError("mosquitto did not start")

    def stop(self):
        self.process.terminate()
        self.process.wait(timeout=10)


@pytest.fixture
def mosquitto(folder):
    if "MQTT" not in built_with():
        pytest.skip("this monosl has no MQTT (cli_parts.sh checks that it says so)")
    if not shutil.which("mosquitto"):
        pytest.skip("no mosquitto broker (scripts/install-deps installs it)")
    broker = Mosquitto(folder)
    yield broker
    if broker.process.poll() is None:
        broker.stop()


class PostgresUri(str):
    """A throw-away PostgreSQL cluster's URI, with the means to stop and start it again."""

    def stop(self):
        subprocess.run(self.as_postgres + [f"{PG_BIN}/pg_ctl", "-D", f"{self.data}/db", "-m", "immediate", "stop"], capture_output=True)

    def start(self):
        subprocess.run(self.as_postgres + [f"{PG_BIN}/pg_ctl", "-D", f"{self.data}/db", "-w", "-l", f"{self.data}/server.log", "-o",
                                           f"-p {self.port} -k {self.data} -c listen_addresses=127.0.0.1", "start"],
                       check=True, capture_output=True)


@pytest.fixture
def postgres(folder):
    """A throw-away PostgreSQL cluster; yields its URI."""
    if "PostgreSQL" not in built_with():
        pytest.skip("this monosl has no PostgreSQL store (cli_parts.sh checks that it says so)")
    if not os.path.exists(os.path.join(PG_BIN, "initdb")):
        pytest.skip("no PostgreSQL server programs (scripts/install-deps installs them)")
    data = tempfile.mkdtemp(prefix="monosl-pg-")
    as_postgres = []
    if os.geteuid() == 0:  # initdb refuses root: the server runs as the postgres user
        user = pwd.getpwnam("postgres")
        os.chown(data, user.pw_uid, user.pw_gid)
        as_postgres = ["runuser", "-u", "postgres", "--"]
    port = free_port()
    subprocess.run(as_postgres + [f"{PG_BIN}/initdb", "-D", f"{data}/db", "-A", "trust", "-U", "postgres", "--no-sync"],
                   check=True, capture_output=True)
    uri = PostgresUri(f"postgresql://postgres@127.0.0.1:{port}/postgres")
    uri.data, uri.port, uri.as_postgres = data, port, as_postgres
    uri.start()
    yield uri
    uri.stop()
    shutil.rmtree(data, ignore_errors=True)
