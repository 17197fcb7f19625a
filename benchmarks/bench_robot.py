"""Robot TAMP benchmark: the pybullet examples over 20 seeds each.

    python benchmarks/bench_robot.py [--seeds N] [--time-limit S] [--algorithm NAME] [--examples a,b]

For each robot example (kitchen, blocked, clean-and-cook: those present), every seed is planned
in this process as `tamp plan` would (the stream module's world rebuilt and reseeded per run),
and the plan is checked by the geometric validator. Prints per example: runs solved and valid,
median and worst wall time (loading the task and its world included), median samples drawn,
the motion-planning queries (how many, how many needed OMPL rather than the straight segment,
the median query time over all of them) and the collision checks made. Then the targets of
issue 7: kitchen median under 5 s, median motion query under 20 ms. (bench_geometry.py measures
collision checks per second and the validity check against bare pybullet.)
Exit status 1 when a target is missed or a run fails.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tampcli import streams  # noqa: E402
from tampcli.commands.stream_plan import configure_geometry  # noqa: E402
from tampcli.validate.geometry import validate_geometry  # noqa: E402

EXAMPLES = ("kitchen", "blocked", "clean-and-cook")
KITCHEN_MEDIAN = 5.0          # seconds
MOTION_QUERY_MEDIAN = 0.020   # seconds


def run(example: str, seeds: int, time_limit: float, algorithm: str) -> dict:
    folder = ROOT / "examples" / example
    times, samples, query_times, checks = [], [], [], []
    solved = valid = straight = 0
    failures = []
    for seed in range(seeds):
        start = time.perf_counter()
        task = streams.load_task(folder / "domain.pddl", folder / "problem.pddl")
        configure_geometry(task, {}, seed)          # a fresh world, seeded: what `tamp plan --seed` does
        geometry = task.code.module.GEOMETRY
        try:
            solution = streams.solve_task(task, algorithm=algorithm, seed=seed, time_limit=time_limit)
            times.append(time.perf_counter() - start)
            samples.append(solution.statistics["samples"])
            queries = geometry.planner.queries
            query_times.extend(q.seconds for q in queries)
            straight += sum(1 for q in queries if q.planner == "direct")
            checks.append(geometry.world.checker.checks)
        finally:
            geometry.close()
        if solution.plan is None:
            failures.append(f"seed {seed}: {solution.status}")
            continue
        solved += 1
        report = validate_geometry(geometry.scene, solution.plan)
        if report.valid:
            valid += 1
        else:
            failures.append(f"seed {seed}: geometrically invalid: {report.failures[0].render()}")
    return {"example": example, "runs": seeds, "solved": solved, "valid": valid,
            "median": statistics.median(times), "worst": max(times), "samples": statistics.median(samples),
            "queries": len(query_times), "straight": straight,
            "query_median": statistics.median(query_times) if query_times else 0.0,
            "checks": statistics.median(checks), "failures": failures}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--algorithm", default="adaptive")
    parser.add_argument("--examples", default=",".join(EXAMPLES))
    args = parser.parse_args(argv)
    try:
        import ompl  # noqa: F401
        import pybullet  # noqa: F401
    except ImportError as exc:
        print(f"skipped: the robot extra is not installed ({exc})")
        return 0
    names = [n for n in args.examples.split(",") if (ROOT / "examples" / n / "scene.json").is_file()]
    print(f"robot examples, {args.seeds} seeds each, algorithm {args.algorithm}, time limit {args.time_limit:g} s")
    header = (f"{'example':<16}{'solved':>8}{'valid':>7}{'median s':>10}{'worst s':>9}{'samples':>9}"
              f"{'queries':>9}{'OMPL':>6}{'query ms':>10}{'checks':>9}")
    print(header)
    results = []
    for name in names:
        r = run(name, args.seeds, args.time_limit, args.algorithm)
        results.append(r)
        print(f"{name:<16}{r['solved']:>5}/{r['runs']:<2}{r['valid']:>7}{r['median']:>10.2f}{r['worst']:>9.2f}"
              f"{r['samples']:>9.0f}{r['queries']:>9}{r['queries'] - r['straight']:>6}"
              f"{1000 * r['query_median']:>10.1f}{r['checks']:>9.0f}", flush=True)
        for f in r["failures"]:
            print(f"    {f}")
    ok = all(not r["failures"] for r in results)
    kitchen = next((r for r in results if r["example"] == "kitchen"), None)
    if kitchen is not None:
        met = kitchen["median"] < KITCHEN_MEDIAN
        ok &= met
        print(f"target: kitchen median {kitchen['median']:.2f} s < {KITCHEN_MEDIAN:g} s: {'met' if met else 'MISSED'}")
    all_queries = [r for r in results if r["queries"]]
    if all_queries:
        worst = max(r["query_median"] for r in all_queries)
        met = worst < MOTION_QUERY_MEDIAN
        ok &= met
        print(f"target: median motion query {1000 * worst:.1f} ms (worst example) < "
              f"{1000 * MOTION_QUERY_MEDIAN:g} ms: {'met' if met else 'MISSED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
