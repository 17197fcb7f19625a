"""Where a rearrangement run's process time goes, phase by phase (issue 26's tail).

    python benchmarks/bench_tail.py 8 7 [8 0 ...]      # pairs n seed: one run each, in this process
    python benchmarks/bench_tail.py --cpu-limit 60 --sizes 7,8 --seeds 0-9

Each run plans examples/rearrange's scene (n, 3 regions, seed) with the focused algorithm and
the default inner planner, as `tamp plan --seed` would, and prints its status, process time,
stream calls, searches, skeletons, and the process time of each phase: the optimistic closure,
building the symbolic problem, grounding (its Datalog model, instantiation, the final build step,
relevance), search, stream calls, the states of plans (`Run.basic_state`), checking plans, and
garbage collection (a `gc.callbacks` timer; it runs inside the other phases, so it is counted in
them too). The phases are timed by wrapping the functions in this process only. `--verbose`
prints every search (closure facts, budget, ground actions, expansions); `--probe N` searches a
failed budgeted problem again with N expansions (not counted) to say whether a plan was there;
`--explain` prints each run's skeletons and stream statistics.
"""
from __future__ import annotations

import argparse
import gc
import statistics
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "examples" / "rearrange"))

import generate  # noqa: E402

from tampcli.ground import build as ground_build, instantiate, reachability, relevance, task as ground_task  # noqa: E402
from tampcli import streams  # noqa: E402
from tampcli.commands.stream_plan import configure_geometry  # noqa: E402
from tampcli.search import run as search_run  # noqa: E402
from tampcli.streams import engine, instances, symbolic  # noqa: E402

sys.path.insert(0, str(ROOT / "benchmarks"))
from bench_robot import process_time_limit  # noqa: E402

PHASES = ("closure", "problem", "datalog", "instantiate", "build", "relevance", "search", "streams",
          "basic_state", "verify", "gc")
TIMES: dict[str, float] = defaultdict(float)


def _timed(owner, attribute: str, phase: str):
    original = getattr(owner, attribute)

    def wrapper(*args, **kwargs):
        start = time.process_time()
        try:
            return original(*args, **kwargs)
        finally:
            TIMES[phase] += time.process_time() - start

    setattr(owner, attribute, wrapper)


_gc_started = [0.0]


def _gc_timer(event, info):
    if event == "start":
        _gc_started[0] = time.process_time()
    else:
        TIMES["gc"] += time.process_time() - _gc_started[0]


VERBOSE = [False]
PROBE = [0]     # expansions of a second search after a budgeted one failed (0: none)


def _logged_plan(original):
    def wrapper(ev, closure, config, domain=None, goal=None, max_expansions=None, builder=None):
        start = time.process_time()
        result = original(ev, closure, config, domain, goal, max_expansions, builder)
        if PROBE[0] and result.steps is None and max_expansions is not None:
            # what the search would have found with no budget (not counted in the run's figures)
            saved = dict(TIMES)
            probe_start = time.process_time()
            probe = original(ev, closure, config, domain, goal, PROBE[0], builder)
            TIMES.clear()
            TIMES.update(saved)
            print(f"      probe with {PROBE[0]} expansions: {probe.expanded} expanded, "
                  f"{'plan of ' + str(len(probe.steps)) if probe.steps else probe.status}, "
                  f"{time.process_time() - probe_start:.2f} s", flush=True)
        if VERBOSE[0]:
            print(f"      search: {len(closure.facts.facts)} closure facts, cut {closure.cut}, budget "
                  f"{max_expansions}, {result.facts} facts {result.actions} actions, {result.expanded} expanded, "
                  f"{'plan of ' + str(len(result.steps)) if result.steps else result.status}, "
                  f"{time.process_time() - start:.2f} s (search {result.search_time:.2f} wall), calls so far "
                  f"{ev.samples}", flush=True)
        return result
    return wrapper


def install() -> None:
    engine.symbolic_plan = _logged_plan(engine.symbolic_plan)
    _timed(engine, "optimistic_closure", "closure")
    _timed(symbolic.ProblemBuilder, "build", "problem")
    # `ground` imports its phases when called: wrapped in their own modules
    _timed(reachability, "explore", "datalog")
    _timed(instantiate, "instantiate", "instantiate")
    _timed(ground_build, "build_task", "build")
    _timed(ground_task, "made", "build")
    _timed(relevance, "prune_irrelevant", "relevance")
    _timed(search_run, "solve", "search")
    _timed(instances.Evaluations, "call", "streams")
    _timed(engine.Run, "basic_state", "basic_state")
    _timed(engine.Run, "verify", "verify")
    gc.callbacks.append(_gc_timer)


def one(n: int, seed: int, folder: str, cpu_limit: float | None, settings: dict | None = None) -> dict:
    TIMES.clear()
    generate.write(folder, *generate.rearrange(n, 3, seed))
    start = time.process_time()
    task = streams.load_task(Path(folder) / "domain.pddl", Path(folder) / "problem.pddl")
    configure_geometry(task, {}, seed)
    geometry = task.code.module.GEOMETRY
    if settings:
        geometry.configure(**settings)
    try:
        with process_time_limit(cpu_limit):
            solution = streams.solve_task(task, algorithm="focused", seed=seed, time_limit=None)
    finally:
        geometry.close()
    s = solution.statistics
    outcomes = [r.outcome for r in solution.skeletons]
    return {"n": n, "seed": seed, "status": solution.status, "cpu": time.process_time() - start,
            "calls": s["samples"], "searches": s["planner_calls"], "skeletons": s["skeletons"],
            "limit": s["complexity_limit"], "steps": len(solution.plan) if solution.plan else None,
            "failed_skeletons": sum(1 for o in outcomes if o and o != "solved"),
            "solution": solution, **{p: TIMES[p] for p in PHASES}}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pairs", nargs="*", type=int, help="n seed n seed ...")
    parser.add_argument("--sizes", help="n values, comma-separated (with --seeds)")
    parser.add_argument("--seeds", default="0-9", help="A-B")
    parser.add_argument("--cpu-limit", type=float, default=60.0)
    parser.add_argument("--probe", type=int, default=0, metavar="EXPANSIONS",
                        help="after a budgeted search fails, search again with this budget and say what it found")
    parser.add_argument("--verbose", action="store_true", help="print every search")
    parser.add_argument("--explain", action="store_true", help="print each run's skeletons and stream calls")
    parser.add_argument("--placement-candidates", type=int, metavar="K",
                        help="sample-pose's best of K (StreamSettings.placement_candidates; 1: independent samples)")
    parser.add_argument("--placement-room", type=float, metavar="M",
                        help="the room (m) that ends sample-pose's search for a better candidate (StreamSettings.placement_room)")
    args = parser.parse_args(argv)
    pairs = list(zip(args.pairs[::2], args.pairs[1::2]))
    if args.sizes:
        a, _, b = args.seeds.partition("-")
        pairs += [(n, s) for n in map(int, args.sizes.split(",")) for s in range(int(a), int(b or a) + 1)]
    VERBOSE[0] = args.verbose
    PROBE[0] = args.probe
    settings = {k: v for k, v in (("placement_candidates", args.placement_candidates),
                                  ("placement_room", args.placement_room)) if v is not None}
    install()
    print(f"{'n':>2} {'seed':>4} {'status':<12}{'cpu s':>7}{'calls':>7}{'srch':>5}{'skel':>5}{'fail':>5}{'lim':>4}"
          + "".join(f"{p[:8]:>9}" for p in PHASES), flush=True)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n, seed in pairs:
            r = one(n, seed, f"{tmp}/n{n}-s{seed}", args.cpu_limit, settings)
            rows.append(r)
            print(f"{n:>2} {seed:>4} {r['status']:<12}{r['cpu']:>7.2f}{r['calls']:>7}{r['searches']:>5}"
                  f"{r['skeletons']:>5}{r['failed_skeletons']:>5}{r['limit']!s:>4}"
                  + "".join(f"{r[p]:>9.2f}" for p in PHASES), flush=True)
            if args.explain:
                print(r["solution"].report(explain=True), flush=True)
            del r["solution"]
    by_n: dict[int, list] = defaultdict(list)
    for r in rows:
        by_n[r["n"]].append(r["cpu"])
    for n, cpu in sorted(by_n.items()):
        ordered = sorted(cpu)
        p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
        median = statistics.median(cpu)
        print(f"n = {n}: {len(cpu)} runs, median {median:.2f}, p95 {p95:.2f}, worst {max(cpu):.2f}, "
              f"p95/median {p95 / median:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
