"""`tamp bench` on a real Dask cluster on 127.0.0.1: a scheduler and 2 workers started here (the
`cluster` extra; `make test` installs it). The smoke suite's results equal the local run's, but for
what is measured (times, memory)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest
from bench_support import SMOKE, gives_the_local_rows, lost_runs_give_no_rows
from cli_support import tamp

from tampcli import exitcodes

distributed = pytest.importorskip(
    "distributed", reason="Dask is not installed: pip install 'tamp[cluster]' (make test installs it)")

HOST = "127.0.0.1"
START_TIMEOUT = 90          # seconds for the scheduler and both workers to be up


def _start(args, log):
    return subprocess.Popen([sys.executable, "-m", *args], stdout=log, stderr=subprocess.STDOUT,
                            stdin=subprocess.DEVNULL, start_new_session=True)


def _stop(process):
    for sig, wait in ((signal.SIGTERM, 15), (signal.SIGKILL, 5)):
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            return
        try:
            process.wait(wait)
            return
        except subprocess.TimeoutExpired:
            continue


@pytest.fixture(scope="module")
def dask_scheduler(tmp_path_factory):
    """The address of a Dask scheduler on 127.0.0.1 with 2 one-thread workers; torn down after."""
    folder = tmp_path_factory.mktemp("dask")
    scheduler_file = folder / "scheduler.json"
    log = open(folder / "cluster.log", "wb")
    processes = [_start(["distributed.cli.dask_scheduler", "--host", HOST, "--port", "0",
                         "--dashboard-address", f"{HOST}:0",
                         "--scheduler-file", str(scheduler_file)], log)]
    try:
        deadline = time.monotonic() + START_TIMEOUT
        while not scheduler_file.exists():
            assert processes[0].poll() is None, (folder / "cluster.log").read_text()
            assert time.monotonic() < deadline, "the Dask scheduler did not start"
            time.sleep(0.1)
        processes.append(_start(["distributed.cli.dask_worker", "--scheduler-file", str(scheduler_file),
                                 "--host", HOST, "--nworkers", "2", "--nthreads", "1",
                                 "--dashboard-address", f"{HOST}:0"], log))
        with distributed.Client(scheduler_file=str(scheduler_file), timeout=START_TIMEOUT) as client:
            client.wait_for_workers(2, timeout=max(1, deadline - time.monotonic()))
            address = client.scheduler.address
        assert address.startswith(f"tcp://{HOST}:")
        yield address, processes
    finally:
        for process in reversed(processes):
            _stop(process)
        log.close()


def _listening(processes) -> set[str]:
    import psutil

    found = set()
    for top in processes:
        parent = psutil.Process(top.pid)
        for process in [parent, *parent.children(recursive=True)]:
            found |= {c.laddr.ip for c in process.net_connections("tcp") if c.status == psutil.CONN_LISTEN}
    return found


def test_the_test_cluster_listens_on_127_0_0_1_only(dask_scheduler):
    assert _listening(dask_scheduler[1]) == {HOST}


def test_the_smoke_suite_on_a_dask_cluster_gives_the_local_results(dask_scheduler, smoke_local, tmp_path, capsys):
    gives_the_local_rows(capsys, tmp_path / "cluster.jsonl", smoke_local[1], "--dask", dask_scheduler[0])


def test_cluster_local_starts_its_own_cluster_and_gives_the_local_results(smoke_local, tmp_path, capsys):
    gives_the_local_rows(capsys, tmp_path / "cluster.jsonl", smoke_local[1], "--cluster", "local")


def test_no_scheduler_at_the_address_is_a_usage_error(tmp_path, capsys, monkeypatch):
    from tampcli.bench import cluster

    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", 2)
    code, _, err = tamp(capsys, "bench", SMOKE, "-o", tmp_path / "r.jsonl", "--dask", f"tcp://{HOST}:9")
    assert code == exitcodes.USAGE_ERROR and "no Dask scheduler answers" in err


def test_runs_the_cluster_loses_give_no_rows_and_a_usage_error(dask_scheduler, tmp_path, capsys, monkeypatch):
    from tampcli.bench import dask_cluster

    lost_runs_give_no_rows(capsys, monkeypatch, dask_cluster, tmp_path / "cluster.jsonl", "--dask", dask_scheduler[0])
