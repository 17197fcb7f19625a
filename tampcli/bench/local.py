"""Runs on this machine: `jobs` at a time, each in a thread that waits for its process."""
from __future__ import annotations

from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor, as_completed

from .runner import run_one, stop_all
from .suite import Run


def run_local(runs: list[Run], jobs: int) -> Iterator[dict]:
    """The rows of `runs`, as they end."""
    pool = ThreadPoolExecutor(max_workers=jobs, thread_name_prefix="tamp-bench")
    try:
        for future in as_completed([pool.submit(run_one, run) for run in runs]):
            yield future.result()
    except BaseException:           # Ctrl-C, or the caller stopped reading: no run goes on without us
        pool.shutdown(wait=False, cancel_futures=True)
        stop_all()
        raise
    finally:
        pool.shutdown(wait=True)
