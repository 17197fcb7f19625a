"""`tamp bench --ray` on a real Ray cluster on 127.0.0.1: a head of 2 CPUs started here with
`ray start` (the `ray` extra; `make test` installs it), and `--ray local`. The smoke suite's
results equal the local run's, but for what is measured (times, memory)."""
from __future__ import annotations

import fcntl
import importlib.util
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from bench_support import SMOKE, gives_the_local_rows, lost_runs_give_no_rows
from cli_support import tamp

from tampcli import exitcodes
from tampcli.bench.ray_cluster import SINGLE_MACHINE

# found, not imported: tamp imports ray itself, once it has told it to keep a cluster on 127.0.0.1 there
if importlib.util.find_spec("ray") is None:
    pytest.skip("Ray is not installed: pip install 'tamp[ray]' (make test installs it)", allow_module_level=True)

HOST = "127.0.0.1"
STOP_TIMEOUT = 20           # seconds for the head's processes to end after SIGTERM


def _group(pgid: int) -> list:
    import psutil

    found = []
    for process in psutil.process_iter():
        try:
            if os.getpgid(process.pid) == pgid:
                found.append(process)
        except (ProcessLookupError, psutil.Error):
            pass
    return found


def _stop(pgid: int) -> None:
    """The head's processes (`ray start` leaves them in its process group) ended: SIGTERM, then SIGKILL."""
    for sig, wait in ((signal.SIGTERM, STOP_TIMEOUT), (signal.SIGKILL, 5)):
        try:
            os.killpg(pgid, sig)
        except ProcessLookupError:
            return
        deadline = time.monotonic() + wait
        while _group(pgid) and time.monotonic() < deadline:
            time.sleep(0.2)


def _ensure_auth_token() -> None:
    """Ray's token authentication is on by default (Ray 2.61): `ray start --head` needs a token, and
    only `ray.init` of a new cluster makes one. The head and its drivers here read Ray's default
    one (~/.ray/auth_token), made by Ray's own `ray get-auth-token --generate` where there is none;
    under a lock, as test workers may start heads at once (a token made twice would differ)."""
    with open(Path(tempfile.gettempdir()) / "tamp-ray-test-token.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        made = subprocess.run([sys.executable, "-m", "ray.scripts.scripts", "get-auth-token", "--generate"],
                              capture_output=True, stdin=subprocess.DEVNULL, timeout=120)
        assert made.returncode == 0, made.stderr.decode(errors="replace")    # (stdout is the token)


@pytest.fixture(scope="module")
def ray_head():
    """The address of a Ray head on 127.0.0.1 with 2 CPUs, and its process group; stopped after.
    Its files go to a short temporary folder: Ray's socket paths must fit in 107 characters."""
    _ensure_auth_token()
    folder = Path(tempfile.mkdtemp(prefix="tamp-ray-test-"))
    command = [sys.executable, "-m", "ray.scripts.scripts", "start", "--head", "--node-ip-address", HOST,
               "--port", "0", "--num-cpus", "2", "--include-dashboard", "false", "--disable-usage-stats",
               "--temp-dir", str(folder)]
    start = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                             env={**os.environ, **SINGLE_MACHINE}, start_new_session=True)
    try:
        out, _ = start.communicate(timeout=120)
        assert start.returncode == 0, out.decode(errors="replace")
        address = (folder / "ray_current_cluster").read_text().strip()
        assert address.startswith(f"{HOST}:")
        yield address, start.pid
    finally:
        _stop(start.pid)
        shutil.rmtree(folder, ignore_errors=True)


def test_the_test_cluster_listens_on_127_0_0_1_only(ray_head):
    listening = {c.laddr.ip.removeprefix("::ffff:") for process in _group(ray_head[1])
                 for c in process.net_connections("tcp") if c.status == "LISTEN"}
    assert listening == {HOST}


def test_the_smoke_suite_on_a_ray_cluster_gives_the_local_results(ray_head, smoke_local, tmp_path, capsys):
    gives_the_local_rows(capsys, tmp_path / "ray.jsonl", smoke_local[1], "--ray", ray_head[0])


def test_ray_local_starts_its_own_cluster_and_gives_the_local_results(smoke_local, tmp_path, capsys):
    gives_the_local_rows(capsys, tmp_path / "ray.jsonl", smoke_local[1], "--ray", "local")


def test_no_cluster_at_the_address_is_a_usage_error(tmp_path, capsys):
    code, _, err = tamp(capsys, "bench", SMOKE, "-o", tmp_path / "r.jsonl", "--ray", f"{HOST}:9")
    assert code == exitcodes.USAGE_ERROR and "no Ray cluster answers there" in err


def test_runs_the_cluster_loses_give_no_rows_and_a_usage_error(ray_head, tmp_path, capsys, monkeypatch):
    from tampcli.bench import ray_cluster

    lost_runs_give_no_rows(capsys, monkeypatch, ray_cluster, tmp_path / "ray.jsonl", "--ray", ray_head[0])
