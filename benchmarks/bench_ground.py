"""Grounding speed: tamp against Fast Downward's translator, and a check that everything grounds.

For the largest problem (by file size) of every domain in ../shared/benchmarks/classical,
tamp grounds the parsed task (`tampcli.ground.ground`, best of --repeat runs) and Fast
Downward's translator (the `fast-downward.translate` package that `up-fast-downward`
installs; `make peers`) translates it in a subprocess, best of --repeat runs. FD's times
are the ones it prints itself, so its interpreter start-up and imports are left out:

  fd total   "Done!" wall-clock: parsing, normalisation, grounding, invariant synthesis,
             SAS+ translation and simplification (what the target, tamp <= 1.5x FD, is about)
  fd ground  only its parsing + normalisation + instantiation phases (the part that does
             what tamp's grounder does; a harsher comparison)

tamp's columns: "ground" is `ground()` alone, "all" adds parsing and checking. The ratios
are tamp ground / fd total and tamp ground / fd ground; their geometric means close the
table. "ops" compares ground action counts with FD's operators: they differ where FD's
mutex reasoning removes operators tamp keeps (e.g. blocks' stack ?x ?x), which is expected.

    python benchmarks/bench_ground.py [--repeat 3] [--all] [--no-fd] [--replay] [--domain NAME ...]

--all grounds every problem (not only the largest) and fails (exit 1) if any does not
ground: the permanent check that the whole benchmark set grounds. --replay also replays
every Fast Downward plan in plans-fd/ on the grounded task (applicability, goal, cost).
`python benchmarks/bench_ground.py --all --no-fd --replay --repeat 1` is the full check.
"""
from __future__ import annotations

import argparse
import importlib.util
import math
import statistics
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))
from shared_folder import shared_benchmarks  # noqa: E402

SHARED = shared_benchmarks("classical")


def problems(all_files: bool, domains: list[str]):
    from bench_frontend import problems as benchmark_problems   # the same choice of files as the parse benchmark

    for name, dom, prob in benchmark_problems(all_files):
        if not domains or name in domains:
            yield name, dom, prob


def tamp_times(dom: Path, prob: Path, repeat: int) -> dict:
    from tampcli.ground import GroundingStats, ground
    from tampcli.lang import load_task

    t0 = time.perf_counter()
    domain, problem, _ = load_task(dom, prob)
    front = time.perf_counter() - t0
    best, stats = math.inf, None
    for _ in range(repeat):
        s = GroundingStats()
        t0 = time.perf_counter()
        task = ground(domain, problem, s)
        elapsed = time.perf_counter() - t0
        if elapsed < best:
            best, stats = elapsed, s
    return {"ground": best, "all": best + front, "actions": stats.actions, "axioms": stats.axioms,
            "facts": stats.facts, "stats": stats, "task": task}


def replay_fd_plans(prob: Path, task) -> list[str]:
    """Replay the problem's plans-fd/*.plan on the grounded task; the problems found, if any."""
    by_label: dict = {}
    for action in task.actions:
        by_label.setdefault((action.name, action.args), []).append(action)
    problems_found = []
    for plan in sorted((prob.parent / "plans-fd").glob(f"{prob.stem}.*.plan")):
        state, cost, expected = task.init, 0, None
        for line in plan.read_text().lower().splitlines():
            line = line.strip()
            if line.startswith(";"):
                found = re.search(r"cost = (\d+)", line)
                expected = int(found.group(1)) if found else expected
            elif line:
                name, *args = line.strip("()").split()
                applicable = [a for a in by_label.get((name, tuple(args)), ()) if a.applicable(state)]
                if not applicable:
                    problems_found.append(f"{plan.name}: {line} is not applicable")
                    break
                state, cost = task.successor(state, applicable[0]), cost + applicable[0].cost
        else:
            if not task.is_goal(state):
                problems_found.append(f"{plan.name}: the goal does not hold at the end")
            elif expected is not None and cost != expected:
                problems_found.append(f"{plan.name}: cost {cost}, the plan says {expected}")
    return problems_found


def fd_available() -> bool:
    return importlib.util.find_spec("fast_downward.translate") is not None


PHASE = re.compile(r"^(Parsing|Normalizing task\.\.\.|Instantiating|Done!):? \[([\d.]+)s CPU, ([\d.]+)s wall-clock\]",
                   re.M)


def fd_times(dom: Path, prob: Path, repeat: int) -> dict | None:
    best = None
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeat):
            result = subprocess.run([sys.executable, "-m", "fast_downward.translate", str(dom), str(prob),
                                     "--sas-file", str(Path(tmp) / "output.sas")],
                                    capture_output=True, text=True, cwd=tmp)
            if result.returncode != 0:
                return None
            phases = {name: float(wall) for name, _, wall in PHASE.findall(result.stdout)}
            ops = re.search(r"Translator operators: (\d+)", result.stdout)
            axioms = re.search(r"Translator axioms: (\d+)", result.stdout)
            run = {"total": phases["Done!"],
                   "ground": phases.get("Parsing", 0) + phases.get("Normalizing task...", 0)
                   + phases.get("Instantiating", 0),
                   "actions": int(ops.group(1)) if ops else None,
                   "axioms": int(axioms.group(1)) if axioms else None}
            if best is None or run["total"] < best["total"]:
                best = run
    return best


def geomean(values):
    values = [v for v in values if v and v > 0]
    return statistics.geometric_mean(values) if values else float("nan")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per problem and tool; the best counts")
    parser.add_argument("--all", action="store_true", help="every problem, not only the largest per domain")
    parser.add_argument("--no-fd", action="store_true", help="do not run Fast Downward's translator")
    parser.add_argument("--domain", action="append", default=[], help="only these domains (repeatable)")
    parser.add_argument("--replay", action="store_true",
                        help="also replay Fast Downward's plans (plans-fd/) on each grounded task; fail if one breaks")
    args = parser.parse_args(argv)
    if not SHARED.is_dir():
        print(f"no benchmarks at {SHARED}", file=sys.stderr)
        return 2
    use_fd = not args.no_fd and fd_available()
    if not args.no_fd and not use_fd:
        print("Fast Downward's translator is not installed (make peers): tamp only", file=sys.stderr)
    header = f"{'domain':16} {'problem':8} {'tamp ground':>11} {'tamp all':>9} {'actions':>8} {'axioms':>7}"
    if use_fd:
        header += f" {'fd total':>9} {'fd ground':>9} {'fd ops':>7} {'fd axioms':>9} {'/total':>7} {'/ground':>7}"
    print(header)
    failures = 0
    ratios_total, ratios_ground = [], []
    for name, dom, prob in problems(args.all, args.domain):
        try:
            tamp = tamp_times(dom, prob, args.repeat)
        except Exception as exc:  # report and go on: --all is a check of every problem
            failures += 1
            print(f"{name:16} {prob.stem:8} FAILED: {exc!r}")
            continue
        line = (f"{name:16} {prob.stem:8} {tamp['ground']:11.3f} {tamp['all']:9.3f} {tamp['actions']:8d} "
                f"{tamp['axioms']:7d}")
        if args.replay:
            broken = replay_fd_plans(prob, tamp["task"])
            failures += bool(broken)
            for text in broken:
                print(f"{name:16} {prob.stem:8} PLAN BROKEN: {text}")
        if use_fd:
            fd = fd_times(dom, prob, args.repeat)
            if fd is None:
                line += f" {'-':>9} {'-':>9}"
            else:
                r_total, r_ground = tamp["ground"] / fd["total"], tamp["ground"] / max(fd["ground"], 1e-4)
                ratios_total.append(r_total)
                ratios_ground.append(r_ground)
                line += (f" {fd['total']:9.3f} {fd['ground']:9.3f} {fd['actions'] or 0:7d} {fd['axioms'] or 0:9d}"
                         f" {r_total:7.2f} {r_ground:7.2f}")
        print(line, flush=True)
    if use_fd and ratios_total:
        print(f"geometric mean of tamp ground / fd total: {geomean(ratios_total):.2f}, "
              f"worst {max(ratios_total):.2f}; tamp ground / fd ground: {geomean(ratios_ground):.2f}, "
              f"worst {max(ratios_ground):.2f}")
    if failures:
        print(f"{failures} problem(s) failed to ground or to replay a plan", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
