"""Runs on a Dask cluster (the `cluster` extra: `pip install 'tamp[cluster]'`), the first-class
engine: it starts faster, in less memory, from a smaller install than Ray (docs/bench.md has the
measurements). Give each worker one thread (`dask worker --nthreads 1`): cluster.py says why.
"""
from __future__ import annotations

import contextlib
from collections.abc import Iterator

from ..lang.errors import UsageError
from . import cluster
from .cluster import LOCAL_HOST, ClusterError, lost_runs
from .runner import run_one
from .suite import Run


def _distributed():
    try:
        import distributed
    except ImportError:
        raise UsageError("--dask and --cluster need Dask: pip install 'tamp[cluster]' "
                         "(dask and distributed)") from None
    return distributed


def run_dask(runs: list[Run], address: str) -> Iterator[dict]:
    """The rows of `runs` as they end on the cluster whose scheduler is at `address`. A run the
    cluster lost (its worker died) gives no row, so that the next call runs it again; when the
    others are done, a ClusterError says how many were lost."""
    distributed = _distributed()
    try:
        client = distributed.Client(address, timeout=cluster.CONNECT_TIMEOUT)
    except (OSError, TimeoutError) as exc:
        raise UsageError(f"--dask {address}: no Dask scheduler answers there: {exc}") from None
    with client:
        futures = [client.submit(run_one, run, pure=False, key=f"tamp-bench-{i}") for i, run in enumerate(runs)]
        lost = []
        try:
            for future in distributed.as_completed(futures):
                try:
                    row = future.result()
                except Exception as exc:        # the worker died, or the task could not reach it
                    lost.append(exc)
                    continue
                yield row
        except BaseException:
            client.cancel(futures)
            raise
    if lost:
        raise lost_runs(lost)


@contextlib.contextmanager
def local_dask_cluster(workers: int = 2) -> Iterator[str]:
    """A real Dask cluster on 127.0.0.1 (a scheduler, `workers` worker processes of one thread), for
    as long as the block runs; its scheduler's address. Every port it opens is on 127.0.0.1 and
    chosen free (the scheduler's HTTP server too: by default it takes 8787 and one cluster blocks
    the next)."""
    distributed = _distributed()
    try:
        local = distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                          host=LOCAL_HOST, dashboard_address=f"{LOCAL_HOST}:0")
    except Exception as exc:                # what a cluster that cannot start raises is Dask's business
        raise ClusterError(f"--cluster local: Dask could not start a cluster on {LOCAL_HOST}: {exc}") from None
    with local:
        yield local.scheduler_address

