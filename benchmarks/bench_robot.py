"""Robot TAMP benchmark: the pybullet examples over 20 seeds each, and the rearrangement family.

    python benchmarks/bench_robot.py [--seeds N] [--time-limit S] [--algorithm NAME] [--examples a,b | all]
    python benchmarks/bench_robot.py --family 1-8 [--regions K] [--two-obstacles] [--plot FILE.png]
                                     [--cpu-limit S] [--each] [--first-seed S] [--stay M]
    python benchmarks/bench_robot.py ... --anytime                # each run searches on until its limit

For each robot example (kitchen, blocked, clean-and-cook, stacking: those present; `--examples
all`: every folder of examples/ with a scene.json, the handovers and kitchen-look too), every
seed is planned in this process as `tamp plan` would (the stream module's world rebuilt and
reseeded per run), and the plan is checked by the geometric validator. Each row of either table (an example, or
a member of the rearrangement family) gives: runs solved, valid and rejected (returned plans the
geometric validator rejects: the soundness target is 0), median, p95 (and p95 / median) and worst
wall time (loading the task and its world included), the same in process time (what a loaded
machine distorts least), median stream calls, the plans' median steps and cost, the largest
carried tilt (degrees from upright, over every seed's plan), the hand path ratio (the plan's hand
path over its motions' straight distances: the median over seeds, and in brackets the worst single
motion of any seed) and the median joint-space path length of the plans (rad). The examples' table
adds the motion-planning queries (how many, how many needed OMPL rather than the straight segment,
the median query time over all of them) and the median collision checks, then the targets of
issue 7: kitchen median under 5 s, median motion query under 20 ms. (bench_geometry.py measures
collision checks per second and the validity check against bare pybullet.)
Exit status 1 when a target is missed or a run fails.

`--family A-B` runs examples/rearrange/generate.py's scenes instead: for each n in A..B, seed s
plans the scene of (n, K regions, s) with seed s (a new scene per seed), then the targets of issue
26 (every run solved within the time limit; `--two-obstacles` also plans the two-obstacle scene,
within 30 s). With `--plot`, and matplotlib importable (not a dependency), the time per n is drawn
to a PNG. `--cpu-limit S` ends each run after S s of process time instead of `--time-limit`'s wall
time (on a machine shared with other jobs a wall-clock limit cuts runs after a few seconds of
computing); `--each` prints every run's status, wall and process time, stream calls and hand path
ratio; `--first-seed S` plans seeds S .. S + SEEDS - 1 (both tables: to finish a
measurement that was cut); `--stay M`: the first M boxes of each scene must end in the region they start in.

With `--anytime` (tampcli/streams/anytime.py: after the first plan, cheaper ones until the time
limit, so every run takes the whole limit) the cost column is the median first plan's cost -> the
median final one's.
"""
from __future__ import annotations

import argparse
import contextlib
import math
import signal
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tampcli import streams  # noqa: E402
from tampcli.commands.stream_plan import configure_geometry  # noqa: E402
from tampcli.validate.geometry import validate_geometry  # noqa: E402

EXAMPLES = ("kitchen", "blocked", "clean-and-cook", "stacking")
KITCHEN_MEDIAN = 5.0          # seconds
MOTION_QUERY_MEDIAN = 0.020   # seconds
TWO_OBSTACLES_LIMIT = 30.0    # seconds
STREAM_SETTINGS: dict = {}    # StreamSettings fields every run's streams get (--placement-candidates)


def run(example: str, seeds: int, time_limit: float, algorithm: str, folders=None, planner: str | None = None,
        each: bool = False, cpu_limit: float | None = None, first_seed: int = 0, anytime: bool = False) -> dict:
    """`folders(seed)`, when given, is the folder to plan for each seed (a generated scene);
    `each` prints every run's figures as it ends; `cpu_limit` ends a run after that much process
    time instead of `time_limit` of wall time (what a machine shared with other jobs distorts least)."""
    times, cpu, samples, query_times, checks = [], [], [], [], []
    tilts, ratios, worst_ratios, joints = [], [], [], []
    steps, costs, first_costs = [], [], []
    solved = valid = straight = 0
    failures = []
    for seed in range(first_seed, first_seed + seeds):
        folder = folders(seed) if folders is not None else ROOT / "examples" / example
        start, start_cpu = time.perf_counter(), time.process_time()
        task = streams.load_task(folder / "domain.pddl", folder / "problem.pddl")
        configure_geometry(task, {}, seed)          # a fresh world, seeded: what `tamp plan --seed` does
        geometry = task.code.module.GEOMETRY
        if STREAM_SETTINGS:
            geometry.configure(**STREAM_SETTINGS)
        try:
            with process_time_limit(cpu_limit):
                solution = streams.solve_task(task, algorithm=algorithm, seed=seed,
                                              time_limit=None if cpu_limit else time_limit, anytime=anytime,
                                              **({"planner": planner} if planner else {}))
            times.append(time.perf_counter() - start)
            cpu.append(time.process_time() - start_cpu)
            samples.append(solution.statistics["samples"])
            queries = geometry.planner.queries
            query_times.extend(q.seconds for q in queries)
            straight += sum(1 for q in queries if q.planner == "direct")
            checks.append(geometry.world.checker.checks)
        finally:
            geometry.close()
        report = None if solution.plan is None else validate_geometry(geometry.scene, solution.plan)
        if each:
            ratio = "" if report is None or report.paths.ratio is None else f", hand ratio {report.paths.ratio:.2f}"
            print(f"    {example} seed {seed}: {solution.status}, {times[-1]:.2f} s wall, {cpu[-1]:.2f} s process, "
                  f"{samples[-1]} stream calls{ratio}", flush=True)
        if report is None:
            failures.append(f"seed {seed}: {solution.status}")
            continue
        solved += 1
        steps.append(len(solution.plan))
        costs.append(solution.plan.cost)
        first_costs.append(solution.statistics["anytime"][0]["cost"] if anytime else solution.plan.cost)
        lengths = report.paths
        joints.append(lengths.joint)
        if lengths.max_tilt is not None:
            tilts.append(math.degrees(lengths.max_tilt.tilt))
        if lengths.ratio is not None:
            ratios.append(lengths.ratio)
            worst_ratios.append(lengths.worst_ratio or 1.0)
        if report.valid:
            valid += 1
        else:
            failures.append(f"seed {seed}: geometrically invalid: {report.failures[0].message}")
    return {"example": example, "runs": seeds, "solved": solved, "valid": valid, "times": times,
            "median": statistics.median(times), "p95": percentile(times, 0.95), "worst": max(times),
            "cpu_median": statistics.median(cpu), "cpu_p95": percentile(cpu, 0.95), "cpu_worst": max(cpu),
            "samples": statistics.median(samples),
            "queries": len(query_times), "straight": straight,
            "query_median": statistics.median(query_times) if query_times else 0.0,
            "checks": statistics.median(checks), "failures": failures,
            "max_tilt": max(tilts, default=0.0), "hand_ratio": statistics.median(ratios) if ratios else 0.0,
            "worst_ratio": max(worst_ratios, default=0.0),
            "joint": statistics.median(joints) if joints else 0.0,
            "steps": statistics.median(steps) if steps else 0, "cost": _cost_text(first_costs, costs)}


def _cost_text(first_costs, costs) -> str:
    """The median plan cost; after an anytime run, the median first plan's -> the median final one's."""
    if not costs:
        return "-"
    final = f"{statistics.median(costs):.2f}"
    first = f"{statistics.median(first_costs):.2f}"
    return final if first_costs == costs else f"{first}->{final}"


@contextlib.contextmanager
def process_time_limit(seconds: float | None):
    """OutOfTime after `seconds` of this process's CPU time (ITIMER_PROF), which solve_task
    catches as it catches its own wall-clock alarm."""
    if not seconds:
        yield
        return
    from tampcli.search.limits import OutOfTime

    def on_limit(signum, frame):
        raise OutOfTime()

    old = signal.signal(signal.SIGPROF, on_limit)
    signal.setitimer(signal.ITIMER_PROF, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, old)


def percentile(values, q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def family(sizes, regions: int, seeds: int, time_limit: float, algorithm: str, two_obstacles: bool,
           plot: str | None, planner: str | None, each: bool = False, cpu_limit: float | None = None,
           first_seed: int = 0, stay: int = 0, anytime: bool = False) -> int:
    sys.path.insert(0, str(ROOT / "examples" / "rearrange"))
    import generate

    print(f"rearrangement family, {regions} regions, {seeds} seeds per n, algorithm {algorithm}, "
          f"planner {planner or 'the default'}, "
          + (f"process time limit {cpu_limit:g} s" if cpu_limit else f"time limit {time_limit:g} s"))
    print(f"{'scene':<16}{RUNS_HEADER}{QUALITY_HEADER}")
    with tempfile.TemporaryDirectory() as tmp:
        cases = [(f"n={n}", lambda s, n=n: generate.write(f"{tmp}/n{n}-s{s}",
                                                          *generate.rearrange(n, regions, s, **_stay(stay, n))))
                 for n in sizes]
        if two_obstacles:
            folder = generate.write(f"{tmp}/two-obstacles", *generate.two_obstacles())
            cases.append(("two-obstacles", lambda s: folder))

        def run_case(case):
            name, folders = case
            limit = min(time_limit, TWO_OBSTACLES_LIMIT) if name == "two-obstacles" else time_limit
            cpu = cpu_limit and (min(cpu_limit, TWO_OBSTACLES_LIMIT) if name == "two-obstacles" else cpu_limit)
            return run(name, seeds, limit, algorithm, folders, planner, each, cpu, first_seed, anytime)

        results, ok = _table(cases, run_case, lambda r: f"{r['example']:<16}{_runs(r)}{_quality(r)}")
    print(f"target: every run solved and valid within its limit: {'met' if ok else 'MISSED'}")
    if plot:
        _plot(results, time_limit, plot)
    return 0 if ok else 1


RUNS_HEADER = (f"{'solved':>8}{'valid':>7}{'rejected':>10}{'median s':>10}{'p95 s':>8}{'p95/med':>9}{'worst s':>9}"
               f"{'cpu med':>9}{'cpu p95':>9}{'p95/med':>9}{'cpu max':>9}{'calls':>8}{'steps':>7}")
QUALITY_HEADER = f"{'max tilt':>10}{'hand ratio':>13}{'joint rad':>11}  cost"


def _runs(r: dict) -> str:
    """A row's runs: solved, valid, rejected, wall and process times, stream calls, plan steps."""
    return (f"{r['solved']:>5}/{r['runs']:<2}{r['valid']:>7}{r['solved'] - r['valid']:>10}"
            f"{r['median']:>10.2f}{r['p95']:>8.2f}{r['p95'] / r['median']:>9.1f}{r['worst']:>9.2f}"
            f"{r['cpu_median']:>9.2f}{r['cpu_p95']:>9.2f}{r['cpu_p95'] / r['cpu_median']:>9.1f}{r['cpu_worst']:>9.2f}"
            f"{r['samples']:>8.0f}{r['steps']:>7.0f}")


def _quality(r: dict) -> str:
    """A row's plans: max carried tilt, hand path ratio (worst motion), joint path length, cost."""
    return (f"{r['max_tilt']:>9.1f}d{r['hand_ratio']:>7.2f} ({r['worst_ratio']:4.1f}){r['joint']:>11.2f}"
            f"  {r['cost']}")


def _stay(stay: int, n: int) -> dict:
    """generate.rearrange's `stay` keyword (at most n), only when asked for."""
    return {"stay": min(stay, n)} if stay else {}


def _table(cases, run_case, line):
    """Each case's results, its table row printed as it ends with its failures under it; and
    whether no case failed."""
    results = []
    for case in cases:
        r = run_case(case)
        results.append(r)
        print(line(r), flush=True)
        for f in r["failures"]:
            print(f"    {f}")
    return results, all(not r["failures"] for r in results)


def _plot(results, time_limit: float, path: str) -> None:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no plot: matplotlib is not installed")
        return
    sized = [r for r in results if r["example"].startswith("n=")]
    ns = [int(r["example"][2:]) for r in sized]
    fig, ax = plt.subplots(figsize=(6, 4))
    for n, r in zip(ns, sized):
        ax.scatter([n] * len(r["times"]), r["times"], s=12, color="0.6")
    ax.plot(ns, [r["median"] for r in sized], "o-", label="median")
    ax.plot(ns, [r["worst"] for r in sized], "s--", label="worst")
    ax.axhline(time_limit, color="red", linewidth=0.8, label="time limit")
    ax.set_xlabel("boxes (n)")
    ax.set_ylabel("wall time per run (s)")
    ax.set_yscale("log")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"plot: {path}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--algorithm", default="adaptive")
    parser.add_argument("--examples", default=",".join(EXAMPLES),
                        help="comma-separated, or `all`: every example folder with a scene.json")
    parser.add_argument("--family", metavar="A-B", help="the rearrangement family for n = A..B instead")
    parser.add_argument("--regions", type=int, default=3, help="the family's k (regions)")
    parser.add_argument("--two-obstacles", action="store_true", help="with --family: the two-obstacle scene too")
    parser.add_argument("--plot", metavar="FILE.png", help="with --family: time per n, if matplotlib is there")
    parser.add_argument("--planner", help="the inner symbolic planner (default: the stream algorithms' own)")
    parser.add_argument("--first-seed", type=int, default=0, help="plan seeds FIRST .. FIRST + SEEDS - 1")
    parser.add_argument("--cpu-limit", type=float, metavar="S",
                        help="end each run after S s of process time instead of --time-limit's wall time")
    parser.add_argument("--each", action="store_true", help="print every run's status, times and stream calls")
    parser.add_argument("--stay", type=int, default=0, metavar="M",
                        help="with --family: the first M boxes must end in the region they start in")
    parser.add_argument("--placement-candidates", type=int, metavar="K",
                        help="sample-pose's best of K (StreamSettings.placement_candidates; 1: independent samples)")
    parser.add_argument("--anytime", action="store_true",
                        help="search on for cheaper plans until the time limit (tamp plan --anytime)")
    args = parser.parse_args(argv)
    if args.placement_candidates is not None:
        STREAM_SETTINGS["placement_candidates"] = args.placement_candidates
    try:
        import ompl  # noqa: F401
        import pybullet  # noqa: F401
    except ImportError as exc:
        print(f"skipped: the robot extra is not installed ({exc})")
        return 0
    if args.family:
        low, _, high = args.family.partition("-")
        sizes = range(int(low), int(high or low) + 1)
        return family(sizes, args.regions, args.seeds, args.time_limit, args.algorithm, args.two_obstacles,
                      args.plot, args.planner, args.each, args.cpu_limit, args.first_seed, args.stay,
                      args.anytime)
    names = (sorted(p.parent.name for p in (ROOT / "examples").glob("*/scene.json")) if args.examples == "all"
             else [n for n in args.examples.split(",") if (ROOT / "examples" / n / "scene.json").is_file()])
    print(f"robot examples, {args.seeds} seeds each, algorithm {args.algorithm}, "
          + (f"process time limit {args.cpu_limit:g} s" if args.cpu_limit else f"time limit {args.time_limit:g} s")
          + (", anytime" if args.anytime else ""))
    print(f"{'example':<16}{RUNS_HEADER}{'queries':>9}{'OMPL':>6}{'query ms':>10}{'checks':>9}{QUALITY_HEADER}")
    results, ok = _table(names, lambda name: run(name, args.seeds, args.time_limit, args.algorithm,
                                                 planner=args.planner, each=args.each, cpu_limit=args.cpu_limit,
                                                 first_seed=args.first_seed, anytime=args.anytime),
                         lambda r: (
        f"{r['example']:<16}{_runs(r)}{r['queries']:>9}{r['queries'] - r['straight']:>6}"
        f"{1000 * r['query_median']:>10.1f}{r['checks']:>9.0f}{_quality(r)}"))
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
