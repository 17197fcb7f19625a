"""What the cluster engines share (dask_cluster.py, ray_cluster.py): the address a local cluster
keeps to, how long to wait for one, and the error a sweep ends with when a cluster cannot be
reached or started or lost some runs.

Each run is one task that calls the same `run_one` as a local sweep, on a worker: the workers
must see the suite's files at the same paths (one machine, or a shared file system) and have
tamp installed. A task is a planner process: one task per worker core, or two planners on one
core measure each other.
"""
from __future__ import annotations

from ..lang.errors import TampError, UsageError

CONNECT_TIMEOUT = 30        # seconds to reach a cluster before giving up
LOCAL_HOST = "127.0.0.1"


class ClusterError(TampError):
    """A cluster that cannot be started, or that lost runs."""
    exit_code = UsageError.exit_code


def lost_runs(lost: list[BaseException]) -> ClusterError:
    """The error a sweep ends with after the runs it could do: the lost ones have no row, so the
    same command run again retries them."""
    return ClusterError(f"{len(lost)} run{'s' * (len(lost) > 1)} lost on the cluster (the first: {lost[0]!r}); "
                        f"they are not in the results file\n  hint: run the same command again to retry them")
