"""The catalogue on a real Dask cluster whose workers come and go: `dask scheduler` and
`dask worker` processes started here, killed and restarted while `sar catalogue --scheduler`
runs. Before, restarting one worker and then killing the other failed 40 of 40 variants ("lost
dependencies"): the base model was scattered once and never sent again."""

import json
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pytest
import trimesh

from .hostile import one_line_error, sar, sar_command, wait_for

pytest.importorskip("distributed")
pytestmark = pytest.mark.slow

from . import shapes  # noqa: E402


def free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


class Cluster:
    """A scheduler and named workers, each its own `python -m dask ...` process."""

    def __init__(self, folder):
        self.folder = folder
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.processes = {}

    def start(self, name, *args):
        log = open(self.folder / f"{name}.log", "w")
        self.processes[name] = subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=log,
                                                stderr=subprocess.STDOUT, start_new_session=True)
        return self.processes[name]

    def log(self, name):
        return (self.folder / f"{name}.log").read_text(encoding="utf-8", errors="replace")

    def scheduler(self):
        self.start("scheduler", "scheduler", "--host", "127.0.0.1", "--port", str(self.port),
                   "--no-dashboard")
        assert wait_for(lambda: "Scheduler at" in self.log("scheduler"), 60), self.log("scheduler")

    def worker(self, name):
        # no nanny: the test kills and restarts workers itself
        self.start(name, "worker", self.address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                   "--name", name)
        assert wait_for(lambda: "Starting established connection" in self.log(name), 60), self.log(name)

    def kill(self, name):
        self.processes[name].send_signal(signal.SIGKILL)
        self.processes[name].wait(timeout=30)

    def stop(self):
        for process in self.processes.values():
            if process.poll() is None:
                process.kill()
                process.wait(timeout=30)


@pytest.fixture
def cluster(tmp_path):
    cluster = Cluster(tmp_path)
    try:
        yield cluster
    finally:
        cluster.stop()


@pytest.fixture
def base(tmp_path):
    mesh = shapes.rounded_box(100, 50, 30, 5)
    path = tmp_path / "rbox.stl"
    trimesh.Trimesh(mesh.vertices, mesh.faces, process=False).export(path)
    return path


def catalogue(base, tmp_path, cluster, count=40):
    sets = tmp_path / "sets.json"
    sets.write_text(json.dumps({"fileFormatVersion": "1",
                                "parameterSets": {f"w{k}": {"width": 110 + k} for k in range(count)}}))
    out = tmp_path / "out"
    command = sar_command("catalogue", base, "-p", sets, "-o", out, "--formats", "stl,glb,obj",
                          "--scheduler", cluster.address)
    return subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, encoding="utf-8"), out


def made(out):
    return len(list(out.glob("*/variant.json")))


def test_the_work_survives_worker_churn(base, tmp_path, cluster):
    cluster.scheduler()
    cluster.worker("a")
    cluster.worker("b")
    run, out = catalogue(base, tmp_path, cluster)
    try:
        assert wait_for(lambda: made(out) >= 2 or run.poll() is not None, 120)
        cluster.kill("a")                  # a worker lost mid-run ...
        cluster.worker("a2")               # ... and one back in its place ...
        assert run.poll() is None, "the run ended before the churn: give it more variants"
        cluster.kill("b")                  # ... then the other lost: only the new one is left
        assert made(out) < 40
        stdout, stderr = run.communicate(timeout=300)
    finally:
        if run.poll() is None:
            run.kill()
    assert run.returncode == 0, stderr
    manifest = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
    assert manifest["num_variants"] == 40 and manifest["num_failed"] == 0
    assert "40 of 40 variant(s)" in stdout
    assert stderr.strip() == ""  # distributed's own logging does not reach the terminal


def test_a_scheduler_lost_mid_run_is_one_line_and_the_made_variants_stay(base, tmp_path, cluster):
    cluster.scheduler()
    cluster.worker("a")
    run, out = catalogue(base, tmp_path, cluster)
    try:
        assert wait_for(lambda: made(out) >= 2 or run.poll() is not None, 120)
        cluster.kill("scheduler")
        stdout, stderr = run.communicate(timeout=120)
    finally:
        if run.poll() is None:
            run.kill()
    message = one_line_error(subprocess.CompletedProcess(run.args, run.returncode, stdout, stderr), 1)
    kept = made(out)
    assert message.startswith(f"sar catalogue: lost the Dask scheduler at {cluster.address} after ")
    assert "run again to make the rest" in message and kept >= 2
    for record in out.glob("*/variant.json"):
        assert json.loads(record.read_text(encoding="utf-8"))["status"] == "ok"


def test_an_unreachable_scheduler_is_one_line(base, tmp_path):
    sets = tmp_path / "sets.json"
    sets.write_text(json.dumps({"fileFormatVersion": "1", "parameterSets": {"a": {"width": 120}}}))
    address = f"tcp://127.0.0.1:{free_port()}"  # nothing listens there
    out = tmp_path / "out"
    run = sar("catalogue", base, "-p", sets, "-o", out, "--scheduler", address)
    message = one_line_error(run, 2)
    assert message == f"sar catalogue: cannot reach the Dask scheduler at {address}: Connection refused"
    assert not out.exists()
    for bad in ("tcp://[bad", "tcp://127.0.0.1:notaport"):
        assert "not a scheduler address" in one_line_error(sar("catalogue", base, "-p", sets, "-o", out,
                                                              "--scheduler", bad), 2)
    assert not Path(out).exists()


def test_something_else_at_the_address_is_one_line(base, tmp_path):
    """A server that is not a scheduler (here: one that answers with junk and keeps the line
    open). distributed read a frame length from the junk (MemoryError) and, at exit, its half-made
    client printed a traceback after 20 s of trying to close."""
    import threading

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen()
    held = []

    def answer():
        while True:
            try:
                connection, _ = server.accept()
            except OSError:
                return
            held.append(connection)
            connection.sendall(bytes(range(256)) * 4)

    threading.Thread(target=answer, daemon=True).start()
    address = f"tcp://127.0.0.1:{server.getsockname()[1]}"
    sets = tmp_path / "sets.json"
    sets.write_text(json.dumps({"fileFormatVersion": "1", "parameterSets": {"a": {"width": 120}}}))
    try:
        run = sar("catalogue", base, "-p", sets, "-o", tmp_path / "out", "--scheduler", address, timeout=120)
    finally:
        server.close()
        for connection in held:
            connection.close()
    message = one_line_error(run, 2)
    assert message.startswith(f"sar catalogue: cannot reach the Dask scheduler at {address}: ")
    assert "Exception ignored" not in run.stderr
