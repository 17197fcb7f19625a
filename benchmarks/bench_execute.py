"""Acting under uncertainty (issue 23): `tamp execute`'s strategies against the noise models.

    python benchmarks/bench_execute.py [--trials N] [--examples a,b] [--levels all|target|S:P,...] [--time-limit S]
                                       [--grid SIGMAS:SLIPS] [--strategies a,b] [--first-seed K]
                                       [--out results.jsonl] [--table results.jsonl]

For each robot example (kitchen, blocked, clean-and-cook; --examples may name any folder of
examples/, such as kitchen-look), each noise level (pose sigma 0, 5 mm,
1 cm, 2 cm at no slip; slip 0.1 and 0.3 at no pose noise; and the target, 1 cm with slip 0.1)
and each strategy, N trials (seeds 0..N-1, the same seeds for every strategy) are executed in
this process as `tamp execute` runs them. The yaw sigma is 5 rad per metre of pose sigma (1 cm:
0.05 rad). One JSON line per cell goes to --out: successes, replans per trial, wall and CPU
seconds per trial, the guarded approaches stopped by a touch per trial, and why the failed
trials failed (counted, and per seed). `--first-seed K` runs
seeds K..K+N-1 instead, to add trials to a cell later: the tables sum the lines of one cell.
`--table FILE` prints the markdown table of docs/performance.md from such a file (successes with
their 95 % Wilson interval; mean and median seconds per trial, mean CPU seconds; added: the mean
over open loop's). The planner's limit is CPU seconds (tampcli/execute/budget.py), so a loaded
machine slows a cell down without failing its trials for want of a plan.
`--grid 0.005,0.01,0.02:0,0.1` runs every pose sigma with every slip (the target level first)
and prints, besides, one row per example and level with a column per strategy: successes and
their 95 % Wilson interval. Then the target of the issue: with replanning, at least 95 %
success at 1 cm and slip 0.1 on every example, where open loop is lower. Exit status 1 when the
target is missed.
"""
from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tampcli.execute.executor import ExecuteOptions, Executor  # noqa: E402
from tampcli.execute.monitor import TOUCHED  # noqa: E402
from tampcli.execute.noise import NoiseModel  # noqa: E402
from tampcli.execute.strategies import STRATEGIES  # noqa: E402
from tampcli.streams import load_task  # noqa: E402

EXAMPLES = ("kitchen", "blocked", "clean-and-cook")
LEVELS = ((0.0, 0.0), (0.005, 0.0), (0.01, 0.0), (0.02, 0.0), (0.0, 0.1), (0.0, 0.3), (0.01, 0.1))
TARGET_LEVEL = (0.01, 0.1)
TARGET_SUCCESS = 0.95
YAW_PER_METRE = 5.0
WILSON_Z = 1.96             # the normal quantile of a 95 % interval
TIME_LIMIT = 10.0           # CPU s per planner call (the executor's limit is on the process's CPU clock)


def cell(task, strategy: str, sigma: float, slip: float, trials: int, time_limit: float, first_seed: int = 0) -> dict:
    noise = NoiseModel(sigma, sigma * YAW_PER_METRE, 0.0, 0.0, slip, False)
    executor = Executor(task, ExecuteOptions(strategy, noise=noise, planner={"time_limit": time_limit}))
    results = [executor.trial(seed) for seed in range(first_seed, first_seed + trials)]
    return {"strategy": strategy, "sigma": sigma, "slip": slip, "trials": trials, "first_seed": first_seed,
            "successes": sum(t.success for t in results), "replans": [len(t.replans) for t in results],
            "seconds": [round(t.seconds, 3) for t in results], "cpu": [round(t.cpu_seconds, 3) for t in results],
            "touches": [sum(d.kind == TOUCHED for d in t.divergences) for t in results],
            "failures": dict(Counter(_why(t.outcome) for t in results if not t.success)),
            "failed": {t.seed: t.outcome for t in results if not t.success}}


def _why(outcome: str) -> str:
    """A failure's reason without its numbers, so that alike ones count together."""
    import re

    return re.sub(r"[0-9.]+ (cm|deg)", "", outcome).split(";")[0].strip()


def merged(lines: list[dict]) -> list[dict]:
    """One line per cell (example, level, strategy): the trials of runs on other seeds summed."""
    cells: dict[tuple, dict] = {}
    for r in lines:
        key = (r["example"], r["sigma"], r["slip"], r["strategy"])
        if key not in cells:
            cells[key] = {**r, "replans": list(r["replans"]), "seconds": list(r["seconds"]),
                          "cpu": list(r.get("cpu", [])), "failures": dict(r["failures"])}
            continue
        cell = cells[key]
        cell["trials"] += r["trials"]
        cell["successes"] += r["successes"]
        cell["replans"] += r["replans"]
        cell["seconds"] += r["seconds"]
        cell["cpu"] += r.get("cpu", [])
        for why, n in r["failures"].items():
            cell["failures"][why] = cell["failures"].get(why, 0) + n
        cell["failed"] = {**cell.get("failed", {}), **r.get("failed", {})}
    return list(cells.values())


def table(lines: list[dict]) -> str:
    """Successes with their Wilson interval, replans, and time per trial: wall seconds (what a
    loaded machine inflates) and CPU seconds, each with what it adds to open loop's mean."""
    rows = ["| example | pose sigma | slip | strategy | success (95 % interval) | replans / trial | "
            "s / trial (median) | added s | CPU s / trial | added CPU s |",
            "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|"]
    base = {(r["example"], r["sigma"], r["slip"]): r for r in lines if r["strategy"] == "open-loop"}

    def added(r, key):
        open_loop = base.get((r["example"], r["sigma"], r["slip"]))
        if open_loop is None or not r.get(key) or not open_loop.get(key):
            return ""
        return f"{statistics.mean(r[key]) - statistics.mean(open_loop[key]):+.2f}"
    for r in lines:
        lo, hi = wilson(r["successes"], r["trials"])
        cpu = f"{statistics.mean(r['cpu']):.2f}" if r.get("cpu") else ""
        rows.append(f"| {r['example']} | {r['sigma'] * 1000:g} mm | {r['slip']:g} | {r['strategy']} | "
                    f"{r['successes']}/{r['trials']} ({lo:.0%}-{hi:.0%}) | {statistics.mean(r['replans']):.2f} | "
                    f"{statistics.mean(r['seconds']):.2f} ({statistics.median(r['seconds']):.2f}) | "
                    f"{added(r, 'seconds')} | {cpu} | {added(r, 'cpu')} |")
    return "\n".join(rows)


def wilson(successes: int, trials: int, z: float = WILSON_Z) -> tuple[float, float]:
    """The Wilson score interval of a success rate (it stays inside [0, 1] at 0/n and n/n)."""
    rate = successes / trials
    centre = (rate + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z * math.sqrt(rate * (1 - rate) / trials + z * z / (4 * trials * trials)) / (1 + z * z / trials)
    return max(0.0, centre - half), min(1.0, centre + half)


def grid_table(lines: list[dict]) -> str:
    """One row per example and level, one column per strategy: successes and their 95 % interval."""
    strategies = [s for s in STRATEGIES if any(r["strategy"] == s for r in lines)]
    rows = ["| example | pose sigma | slip | " + " | ".join(strategies) + " |",
            "|---|---:|---:|" + "---:|" * len(strategies)]
    levels = list(dict.fromkeys((r["example"], r["sigma"], r["slip"]) for r in lines))
    for example, sigma, slip in sorted(levels, key=lambda k: (EXAMPLES.index(k[0]) if k[0] in EXAMPLES else 99,
                                                                k[2], k[1])):
        cells = []
        for strategy in strategies:
            at = [r for r in lines if (r["example"], r["sigma"], r["slip"], r["strategy"]) ==
                  (example, sigma, slip, strategy)]
            if not at:
                cells.append("")
                continue
            k, n = sum(r["successes"] for r in at), sum(r["trials"] for r in at)
            lo, hi = wilson(k, n)
            cells.append(f"{k}/{n} ({lo:.0%}-{hi:.0%})")
        rows.append(f"| {example} | {sigma * 1000:g} mm | {slip:g} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def grid_levels(text: str) -> tuple[tuple[float, float], ...]:
    """`SIGMAS:SLIPS` (each comma-separated): every pair, the target level first."""
    sigmas, slips = text.split(":")
    pairs = [(float(a), float(b)) for b in slips.split(",") for a in sigmas.split(",")]
    return tuple(sorted(pairs, key=lambda pair: pair != TARGET_LEVEL))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument("--first-seed", type=int, default=0,
                        help="seeds first..first+N-1 (a later run adds trials to a cell: --table sums them)")
    parser.add_argument("--examples", default=",".join(EXAMPLES))
    parser.add_argument("--time-limit", type=float, default=TIME_LIMIT, help="CPU seconds per planner call")
    parser.add_argument("--levels", default="all",
                        help="all; target (1 cm with slip 0.1 only); or SIGMA:SLIP pairs, comma-separated")
    parser.add_argument("--grid", default=None, metavar="SIGMAS:SLIPS",
                        help="every pose sigma with every slip, e.g. 0.005,0.01,0.02:0,0.1 (instead of --levels)")
    parser.add_argument("--strategies", default=",".join(STRATEGIES), help="the strategies to run, comma-separated")
    parser.add_argument("--out", default=None, help="append one JSON line per cell to this file")
    parser.add_argument("--table", default=None, help="print the table of a results file and check the target")
    args = parser.parse_args()
    unknown = set(args.strategies.split(",")) - set(STRATEGIES)
    if unknown:
        parser.error(f"unknown strategies {', '.join(sorted(unknown))}: choose from {', '.join(STRATEGIES)}")
    if args.table:
        lines = [json.loads(line) for line in Path(args.table).read_text().splitlines() if line.strip()]
    else:
        lines = []
        levels = grid_levels(args.grid) if args.grid else {"all": LEVELS, "target": (TARGET_LEVEL,)}.get(
            args.levels) or tuple(tuple(float(x) for x in pair.split(":")) for pair in args.levels.split(","))
        for example in args.examples.split(","):
            folder = ROOT / "examples" / example
            task = load_task(folder / "domain.pddl", folder / "problem.pddl")
            for sigma, slip in levels:
                for strategy in args.strategies.split(","):
                    row = {"example": example, **cell(task, strategy, sigma, slip, args.trials, args.time_limit,
                                                      args.first_seed)}
                    lines.append(row)
                    print(json.dumps(row), flush=True)
                    if args.out:
                        with open(args.out, "a") as f:
                            f.write(json.dumps(row) + "\n")
    lines = merged(lines)
    print(table(lines))
    print()
    print(grid_table(lines))
    missed = []
    for example in sorted({r["example"] for r in lines}):
        at = {r["strategy"]: r for r in lines if r["example"] == example and (r["sigma"], r["slip"]) == TARGET_LEVEL}
        if "open-loop" not in at or len(at) < 2:
            continue
        best = max((r for s, r in at.items() if s != "open-loop"), key=lambda r: r["successes"] / r["trials"])
        rate = best["successes"] / best["trials"]
        open_rate = at["open-loop"]["successes"] / at["open-loop"]["trials"]
        print(f"{example}: best replanning {best['strategy']} {rate:.0%}, open loop {open_rate:.0%} at 1 cm, slip 0.1")
        if rate < TARGET_SUCCESS:
            missed.append(example)
    if missed:
        print(f"target missed (>= {TARGET_SUCCESS:.0%} with replanning at 1 cm and slip 0.1): {', '.join(missed)}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
