"""Time-optimal timing: tamp's TOPP-RA (tampcli/geometry/topp.py) against the toppra library.

    python benchmarks/bench_timing.py [--paths 40] [--seed 0]

For random Panda-limit paths of 3 to 60 waypoints, both time the same clamped spline on the same
grid: the durations' largest relative difference, and the process time per path of each. Then the
cost of importing each in a fresh interpreter (process time of `python -c "import ..."` minus that
of `python -c "pass"`), which every `tamp plan` of a robot problem pays once. toppra is a dev
dependency, the peer; tamp's own timing needs numpy only.
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from tampcli.geometry import topp

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "geometry"))
from toppra_reference import toppra_trajectory  # noqa: E402

VELOCITY = np.array([2.175] * 4 + [2.61] * 3) * 0.95
ACCELERATION = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]) * 0.95
SIZES = (3, 5, 10, 20, 30, 60)


def with_toppra(points, grid):
    solved = toppra_trajectory(points, VELOCITY, ACCELERATION, grid)
    return None if solved is None else solved.duration


def import_cost(module: str, repeats: int = 3) -> float:
    def process_seconds(code):
        best = []
        for _ in range(repeats):
            before = time.process_time(), *_children()
            subprocess.run([sys.executable, "-c", code], check=True)
            after = time.process_time(), *_children()
            best.append(sum(after[1:]) - sum(before[1:]))
        return min(best)
    return process_seconds(f"import {module}") - process_seconds("pass")


def _children():
    import os
    t = os.times()
    return t.children_user, t.children_system


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--paths", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    ours, theirs, worst = {}, {}, 0.0
    with_toppra(np.cumsum(rng.normal(0, 0.3, (4, 7)), axis=0), 100)           # its import and first call
    for k in range(args.paths):
        n = SIZES[k % len(SIZES)]
        points = np.cumsum(rng.normal(0.0, 0.3, (n, 7)), axis=0)
        grid = max(100, 4 * n)
        start = time.process_time()
        solved = topp.parameterize(points, VELOCITY, ACCELERATION, grid)
        middle = time.process_time()
        reference = with_toppra(points, grid)
        end = time.process_time()
        ours.setdefault(n, []).append(middle - start)
        theirs.setdefault(n, []).append(end - middle)
        if solved is not None and reference is not None:
            worst = max(worst, abs(solved[3] - reference) / reference)
    print(f"{'waypoints':>9} {'tamp ms':>8} {'toppra ms':>10} {'ratio':>6}")
    for n in SIZES:
        a, b = statistics.median(ours[n]) * 1e3, statistics.median(theirs[n]) * 1e3
        print(f"{n:>9} {a:>8.2f} {b:>10.2f} {a / b:>6.2f}")
    print(f"durations: largest relative difference {worst:.2e}")
    mine, peer = import_cost("tampcli.geometry.topp"), import_cost("toppra")
    print(f"import (process s): tamp's topp {mine:.3f}, toppra {peer:.3f} ({peer / max(mine, 1e-3):.1f}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
