"""Stream planning benchmark: every example with every algorithm over 20 seeds.

    python benchmarks/bench_streams.py [--seeds N] [--time-limit S] [--planner NAME]

Prints, per example and algorithm, how many runs solved (and validated), the median and
the worst solve time, and the median samples drawn and skeletons tried; then the
targets of issue 6: focused and adaptive draw at least 5x fewer samples than incremental
on the blocking example, and every algorithm's median solve time is under 1 s.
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
from tampcli.streams.validation import validate_plan  # noqa: E402

EXAMPLES = ("continuous-blocks", "point-robot")
BLOCKING = "continuous-blocks"
ALGORITHMS = ("incremental", "focused", "binding", "adaptive")
SAMPLE_RATIO = 5.0
MEDIAN_TIME = 1.0


def run(example: str, algorithm: str, seeds: int, time_limit: float, planner: str) -> dict:
    folder = ROOT / "examples" / example
    times, samples, skeletons, solved, valid = [], [], [], 0, 0
    for seed in range(seeds):
        task = streams.load_task(folder / "domain.pddl", folder / "problem.pddl")
        start = time.perf_counter()
        solution = streams.solve_task(task, algorithm=algorithm, planner=planner, seed=seed, time_limit=time_limit)
        times.append(time.perf_counter() - start)
        samples.append(solution.statistics["samples"])
        skeletons.append(solution.statistics["skeletons"])
        if solution.plan is not None:
            solved += 1
            valid += validate_plan(task, solution.plan).valid
    return {"solved": solved, "valid": valid, "time": statistics.median(times), "worst": max(times),
            "samples": statistics.median(samples), "skeletons": statistics.median(skeletons)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--planner", default=streams.DEFAULT_PLANNER)
    args = parser.parse_args(argv)
    print(f"{'example':<18} {'algorithm':<12} {'solved':>7} {'valid':>6} {'median s':>9} {'worst s':>8} "
          f"{'samples':>8} {'skeletons':>9}")
    results: dict[tuple[str, str], dict] = {}
    for example in EXAMPLES:
        for algorithm in ALGORITHMS:
            r = results[example, algorithm] = run(example, algorithm, args.seeds, args.time_limit, args.planner)
            print(f"{example:<18} {algorithm:<12} {r['solved']:>4}/{args.seeds:<2} {r['valid']:>6} "
                  f"{r['time']:>9.3f} {r['worst']:>8.3f} {r['samples']:>8.1f} {r['skeletons']:>9.1f}")
    ok = all(r["solved"] == args.seeds and r["valid"] == args.seeds for r in results.values())
    print()
    incremental = results[BLOCKING, "incremental"]["samples"]
    for algorithm in ("focused", "adaptive"):
        ratio = incremental / max(results[BLOCKING, algorithm]["samples"], 1)
        met = ratio >= SAMPLE_RATIO
        ok &= met
        print(f"{'ok  ' if met else 'MISS'} {BLOCKING}: incremental draws {ratio:.1f}x the samples of {algorithm} "
              f"(target >= {SAMPLE_RATIO:g}x)")
    for (example, algorithm), r in results.items():
        met = r["time"] < MEDIAN_TIME
        ok &= met
        if not met:
            print(f"MISS {example} {algorithm}: median {r['time']:.3f} s (target < {MEDIAN_TIME:g} s)")
    slowest = max(results.items(), key=lambda kv: kv[1]["time"])
    print(f"slowest median: {slowest[0][0]} {slowest[0][1]} {slowest[1]['time']:.3f} s (target < {MEDIAN_TIME:g} s)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
