"""Runs on a Ray cluster (the `ray` extra: `pip install 'tamp[ray]'`): `--ray HOST:PORT` joins a
running cluster as its driver, `--ray local` starts one on 127.0.0.1 for the sweep. Each run is a
task of one CPU (cluster.py says why), so a node runs as many at a time as it has CPUs (`ray
start --num-cpus N`).
"""
from __future__ import annotations

import contextlib
import os
import socket
import tempfile
from collections.abc import Iterator
from urllib.parse import urlsplit

from ..lang.errors import UsageError
from . import cluster
from .cluster import LOCAL_HOST, ClusterError, lost_runs
from .runner import run_one
from .suite import Run

LOCAL = "local"             # Ray's own word, in ray.init, for "start a new cluster here"
# On Linux Ray turns a loopback address into the machine's network address, for the processes it
# starts and for the cluster it connects to, unless told that clusters of several machines are
# off: a cluster on 127.0.0.1 then stays there, every port included
SINGLE_MACHINE = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}
# a cluster tamp starts for a sweep reports nothing to Ray's usage statistics
NO_USAGE_STATS = {"RAY_USAGE_STATS_ENABLED": "0"}


def _ray(address: str):
    if address == LOCAL or _is_loopback(address):
        for name, value in SINGLE_MACHINE.items():
            os.environ.setdefault(name, value)      # read when ray is first imported
    try:
        import ray
    except ImportError:
        raise UsageError("--ray needs Ray: pip install 'tamp[ray]'") from None
    return ray


def _host_port(address: str) -> tuple[str, int] | None:
    """The host and port of HOST:PORT or ray://HOST:PORT; None for Ray's other forms ('auto')."""
    try:
        parts = urlsplit(address if "://" in address else f"//{address}")
        return (parts.hostname, parts.port) if parts.hostname and parts.port else None
    except ValueError:              # a port that is no number
        return None


def _is_loopback(address: str) -> bool:
    host = (_host_port(address) or ("",))[0]
    return host == "localhost" or host.startswith("127.") or host == "::1"


@contextlib.contextmanager
def ray_connection(address: str, workers: int = 2) -> Iterator[None]:
    """This process connected, as the driver, to the Ray cluster whose head is at `address`, or
    for `local` to a new cluster of `workers` CPUs on 127.0.0.1 (its files in a temporary folder),
    for as long as the block runs."""
    ray = _ray(address)
    quiet = dict(log_to_driver=False, logging_level="ERROR")    # the runs' output is in their rows
    if address == LOCAL:
        for name, value in NO_USAGE_STATS.items():
            os.environ.setdefault(name, value)
        folder = tempfile.TemporaryDirectory(prefix="tamp-ray-")
        try:
            ray.init(address=LOCAL, num_cpus=workers, include_dashboard=False, _node_ip_address=LOCAL_HOST,
                     _temp_dir=folder.name, **quiet)
        except Exception as exc:            # what a cluster that cannot start raises is Ray's business
            folder.cleanup()
            raise ClusterError(f"--ray local: Ray could not start a cluster on {LOCAL_HOST}: {exc}") from None
    else:
        folder = None
        where = _host_port(address)
        try:
            if where:                       # Ray itself retries for a minute and more before it gives up
                socket.create_connection(where, timeout=cluster.CONNECT_TIMEOUT).close()
            ray.init(address=address, **quiet)
        except Exception as exc:
            raise UsageError(f"--ray {address}: no Ray cluster answers there: {exc}") from None
    try:
        yield
    finally:
        ray.shutdown()
        if folder is not None:
            folder.cleanup()


def run_ray(runs: list[Run]) -> Iterator[dict]:
    """The rows of `runs` as they end, on the cluster this process is connected to (ray_connection).
    A run the cluster lost gives no row, so that the next call runs it again; when the others are
    done, a ClusterError says how many were lost."""
    import ray

    task = ray.remote(num_cpus=1)(run_one)
    pending = [task.remote(run) for run in runs]
    lost = []
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            try:
                row = ray.get(done[0])
            except ray.exceptions.RayError as exc:      # the task failed, or its worker or node died
                lost.append(exc)
                continue
            yield row
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    if lost:
        raise lost_runs(lost)
