"""Benchmark tamp's planners against pyperplan and Fast Downward on the shared classical problems.

    python benchmarks/bench_search.py                         # every suite, every problem, 60 s each
    python benchmarks/bench_search.py --suite gbfs-hff --domains gripper,blocks --time-limit 20
    python benchmarks/bench_search.py --startup               # start-up against its budget only
    python benchmarks/bench_search.py --suite astar-lmcut --peers fd   # without pyperplan

One process at a time, each planner on the same problem in turn, wall-clock times of the whole
process (parse and translate included). Suites:

  gbfs-hff     tamp -p gbfs -H hff             vs  pyperplan -s gbf -H hff      (target: >= 10x faster),
                                                   pymimir's gbfs_eager with its FF heuristic (C++)
  lama-first   tamp -p lama-first              vs  fast-downward --alias lama-first   (median <= 2x FD)
  astar-lmcut  tamp -p astar -H lmcut          vs  fast-downward astar(lmcut()), pyperplan -s astar -H lmcut
                                                   (same optimal costs, median within 10x FD), on the
                                                   problems FD proved optimal in fd-reference.tsv

Peers are optional (`make peers` installs pyperplan and Fast Downward; pymimir is `pip install pymimir`
into the same venv): a missing peer is reported and skipped. Results go to stdout and, as TSV, to
bench-results/search-<suite>.tsv (search-<suite>-subset.tsv with --domains or --problems). The
start-up figures are medians of interleaved runs, wall-clock and CPU (a busy machine stretches
wall-clock times of every planner, CPU times much less).
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from shared_folder import shared_benchmarks

ROOT = Path(__file__).resolve().parent.parent
# $TAMP_BENCHMARKS: a folder of classical problems other than the shared ones
BENCHMARKS = Path(os.environ.get("TAMP_BENCHMARKS") or shared_benchmarks("classical"))
RESULTS = ROOT / "bench-results"
PYTHON = sys.executable


@dataclass
class Run:
    planner: str
    solved: bool
    seconds: float
    cost: float | None = None
    evaluated: int | None = None
    search_seconds: float | None = None
    expanded: int | None = None
    note: str = ""
    peak_kb: int | None = None
    plan: str = ""                  # the plan file's text (tamp's runs), for a judge such as VAL

    @property
    def expansion_rate(self) -> float | None:
        if self.expanded and self.search_seconds:
            return self.expanded / self.search_seconds
        return None


def proven_by_fd() -> set[tuple[str, str]]:
    """(domain, problem) pairs whose optimum FD's A* with LM-cut proved (fd-reference.tsv)."""
    out = set()
    reference = BENCHMARKS / "fd-reference.tsv"
    if reference.exists():
        rows = [line.split("\t") for line in reference.read_text().splitlines() if line and not line.startswith("#")]
        header = rows[0]
        for row in rows[1:]:
            record = dict(zip(header, row))
            if record.get("opt_status") == "solved" and record.get("opt_config") == "opt":
                out.add((record["domain"], record["problem"]))
    return out


def problems(domains: list[str] | None, names: list[str] | None, only: set | None = None):
    for folder in sorted(p for p in BENCHMARKS.iterdir() if p.is_dir()):
        if domains and folder.name not in domains:
            continue
        for problem in sorted(folder.glob("p[0-9]*.pddl")):
            if names and problem.stem not in names:
                continue
            if only is not None and (folder.name, problem.stem) not in only:
                continue
            domain = folder / f"domain-{problem.stem}.pddl"
            if not domain.exists():
                domain = folder / "domain.pddl"
            yield folder.name, problem.stem, domain, problem


def timed(cmd: list[str], limit: float, cwd: str | None = None) -> tuple[int | None, str, float, int]:
    """(exit code, None on timeout; stdout and stderr; wall seconds; peak resident memory in KB of the
    process and the children it waited for, as wait4 reports it: FD's driver, translator and search)."""
    start = time.perf_counter()
    with tempfile.TemporaryFile("w+") as out:
        proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, text=True, cwd=cwd,
                                start_new_session=True)
        killed = []
        timer = threading.Timer(limit + 5, lambda: (killed.append(True), os.killpg(proc.pid, signal.SIGKILL)))
        timer.start()
        try:
            _, status, usage = os.wait4(proc.pid, 0)
        finally:
            timer.cancel()
        seconds = time.perf_counter() - start
        proc.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        text = out.read()
    return None if killed else proc.returncode, text, seconds, usage.ru_maxrss


def statistic(text: str, name: str) -> float | None:
    """The number that begins row `name` of tamp's statistics (`expanded   12,345`, `search time
    0.032 s`), or None when the output has no such row."""
    m = re.search(rf"^\s*{re.escape(name)}\s+([0-9][0-9,]*(?:\.[0-9]+)?)", text, re.MULTILINE)
    return float(m.group(1).replace(",", "")) if m else None


def run_tamp(args: list[str], domain: Path, problem: Path, limit: float) -> Run:
    with tempfile.TemporaryDirectory() as tmp:
        plan_file = Path(tmp) / "plan"
        code, text, seconds, peak = timed([PYTHON, "-m", "tampcli", "plan", str(domain), str(problem), *args,
                                     "--time-limit", str(limit), "--plan-file", str(plan_file)], limit)
        cost, plan = None, ""
        if plan_file.exists():
            plan = plan_file.read_text()
            m = re.search(r"; cost = ([0-9.]+)", plan)
            cost = float(m.group(1)) if m else None
    evaluated, expanded = statistic(text, "evaluated"), statistic(text, "expanded")
    return Run("tamp " + " ".join(args), code == 0 and cost is not None, seconds, cost,
               None if evaluated is None else int(evaluated), statistic(text, "search time"),
               None if expanded is None else int(expanded),
               "" if code == 0 else f"exit {code}", peak, plan)


def pyperplan_command() -> list[str] | None:
    exe = shutil.which("pyperplan") or str(Path(PYTHON).with_name("pyperplan"))
    return [exe] if Path(exe).exists() else None


def run_pyperplan(search: str, heuristic: str, domain: Path, problem: Path, limit: float) -> Run:
    cmd = pyperplan_command()
    with tempfile.TemporaryDirectory() as tmp:
        local = Path(tmp) / problem.name          # pyperplan writes <problem>.soln beside the problem
        shutil.copy(problem, local)
        code, text, seconds, peak = timed([*cmd, "-s", search, "-H", heuristic, str(domain), str(local)], limit, tmp)
        soln = local.with_suffix(local.suffix + ".soln")
        cost = float(len([l for l in soln.read_text().splitlines() if l.strip().startswith("(")])) \
            if soln.exists() else None
    expanded = re.search(r"(\d+) Nodes expanded", text)
    search_time = re.search(r"Search time: ([0-9.]+(?:e[+-]?[0-9]+)?)", text)   # pyperplan logs "2.6e+01"
    return Run(f"pyperplan {search} {heuristic}", cost is not None, seconds, cost,
               None, float(search_time.group(1)) if search_time else None,
               int(expanded.group(1)) if expanded else None, "timeout" if code is None else "")


# pymimir (a C++ planning library with Python bindings) is driven through its Python API in a
# process of its own, like the other peers; its grounder chatters on stdout, so the result is the
# last line, marked
MIMIR_RUNNER = """
import sys, time
import pymimir as pm
domain, problem, limit, search = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
p = pm.Problem(pm.Domain(domain), problem)
h = pm.FFHeuristic(p)
expanded = [0]
def count(state):
    expanded[0] += 1
run = pm.gbfs_eager if search == "gbfs_eager" else pm.gbfs_lazy
start = time.perf_counter()
r = run(p, p.get_initial_state(), h, max_time_seconds=limit, on_expand_state=count)
seconds = time.perf_counter() - start
print(f"MIMIR status={r.status} cost={r.solution_cost if r.solution is not None else None} "
      f"expanded={expanded[0]} search={seconds:.4f}")
"""


def mimir_available() -> bool:
    import importlib.util

    return importlib.util.find_spec("pymimir") is not None


def run_mimir(search: str, domain: Path, problem: Path, limit: float) -> Run:
    with tempfile.TemporaryDirectory() as tmp:
        code, text, seconds, peak = timed([PYTHON, "-c", MIMIR_RUNNER, str(domain), str(problem), str(limit), search],
                                    limit, tmp)
    m = re.search(r"^MIMIR status=(\S+) cost=(\S+) expanded=(\d+) search=([0-9.]+)", text, re.MULTILINE)
    solved = bool(m) and m.group(1) == "solved" and m.group(2) != "None"
    return Run(f"pymimir {search} ff", solved, seconds, float(m.group(2)) if solved else None, None,
               float(m.group(4)) if m else None, int(m.group(3)) if m else None,
               "timeout" if code is None else ("" if code == 0 else f"exit {code}"))


def downward_script() -> Path | None:
    import importlib.util

    # found, not imported: importing it loads unified-planning, and a forked child's peak memory
    # starts at this process's
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        return None
    script = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    return script if script.exists() else None


def run_downward(args: list[str], domain: Path, problem: Path, limit: float) -> Run:
    """`args`: driver options (--alias ...) then, after "--search" if any, the search options."""
    script = downward_script()
    cut = args.index("--search") if "--search" in args else len(args)
    driver, search = args[:cut], args[cut:]
    with tempfile.TemporaryDirectory() as tmp:
        code, text, seconds, peak = timed([PYTHON, str(script), "--overall-time-limit", f"{int(limit)}s",
                                     "--plan-file", "plan", *driver, str(domain), str(problem), *search],
                                    limit, tmp)
        plans = sorted(Path(tmp).glob("plan*"))
        cost = None
        if plans:
            m = re.search(r"; cost = ([0-9.]+)", plans[-1].read_text())
            cost = float(m.group(1)) if m else None
    evaluated = re.findall(r"Evaluated (\d+) state", text)
    expanded = re.findall(r"Expanded (\d+) state", text)
    search_time = re.findall(r"Search time: ([0-9.]+)s", text)
    return Run("fd " + " ".join(args), cost is not None, seconds, cost,
               int(evaluated[-1]) if evaluated else None, float(search_time[-1]) if search_time else None,
               int(expanded[-1]) if expanded else None, "" if code == 0 else f"exit {code}", peak)


SUITES = {
    "gbfs-hff": (["-p", "gbfs", "-H", "hff"], [("pyperplan", ("gbf", "hff")), ("mimir", ("gbfs_eager",))]),
    "lama-first": (["-p", "lama-first"], [("fd", ["--alias", "lama-first"])]),
    "astar-lmcut": (["-p", "astar", "-H", "lmcut"], [("fd", ["--search", "astar(lmcut())"]),
                                                     ("pyperplan", ("astar", "lmcut"))]),
}


def run_peer(kind, args, domain, problem, limit) -> Run | None:
    if kind == "pyperplan":
        return run_pyperplan(*args, domain, problem, limit) if pyperplan_command() else None
    if kind == "fd":
        return run_downward(args, domain, problem, limit) if downward_script() else None
    if kind == "mimir":
        return run_mimir(*args, domain, problem, limit) if mimir_available() else None
    raise ValueError(kind)


def fmt(run: Run | None) -> str:
    if run is None:
        return "-"
    if not run.solved:
        return f"unsolved ({run.note or 'no plan'}) {run.seconds:.2f}s"
    cost = f"{run.cost:g}" if run.cost is not None else "?"
    return f"{run.seconds:.2f}s cost {cost}"


def suite(name: str, domains, names, limit: float, every_problem: bool = False, only_peers=None) -> None:
    tamp_args, peers = SUITES[name]
    if only_peers is not None:
        peers = [(kind, args) for kind, args in peers if kind in only_peers]
    only = proven_by_fd() if name == "astar-lmcut" and not every_problem else None
    rows = []
    print(f"\n== {name}: tamp {' '.join(tamp_args)} vs {', '.join(k for k, _ in peers)}  (limit {limit:g} s)")
    for domain_name, problem_name, domain, problem in problems(domains, names, only):
        mine = run_tamp(tamp_args, domain, problem, limit)
        theirs = [run_peer(kind, args, domain, problem, limit) for kind, args in peers]
        rows.append((domain_name, problem_name, mine, theirs))
        cells = [f"{domain_name}/{problem_name}", fmt(mine)] + [fmt(t) for t in theirs]
        ratios = [f"x{t.seconds / mine.seconds:.1f}" for t in theirs if t and t.solved and mine.solved]
        print("  " + " | ".join(cells) + ("  " + " ".join(ratios) if ratios else ""), flush=True)
    # a run over some domains, problems or peers keeps the whole suite's last results
    summarize(name, rows, peers, "" if not (domains or names or only_peers is not None) else "-subset")


def summarize(name, rows, peers, tag: str = "") -> None:
    RESULTS.mkdir(exist_ok=True)
    with open(RESULTS / f"search-{name}{tag}.tsv", "w") as out:
        out.write("domain\tproblem\tplanner\tsolved\tseconds\tcost\tevaluated\texpanded\tsearch_seconds\tnote\n")
        for d, p, mine, theirs in rows:
            for r in (mine, *theirs):
                if r is not None:
                    out.write(f"{d}\t{p}\t{r.planner}\t{r.solved}\t{r.seconds:.3f}\t{r.cost}\t{r.evaluated}\t"
                              f"{r.expanded}\t{r.search_seconds}\t{r.note}\n")
    print(f"-- {name}: tamp solved {sum(m.solved for _, _, m, _ in rows)}/{len(rows)}")
    for i, (kind, _) in enumerate(peers):
        pairs = [(m, t[i]) for _, _, m, t in rows if t[i] is not None]
        if not pairs:
            print(f"   {kind}: not installed")
            continue
        both = [(m, t) for m, t in pairs if m.solved and t.solved]
        only_peer = [(m, t) for m, t in pairs if t.solved and not m.solved]
        print(f"   {kind}: solved {sum(t.solved for _, t in pairs)}/{len(pairs)}; solved by {kind} but not tamp: "
              f"{len(only_peer)}")
        if both:
            ratios = [t.seconds / m.seconds for m, t in both]
            print(f"   time ratio {kind}/tamp on {len(both)} both solved: median {statistics.median(ratios):.2f}, "
                  f"min {min(ratios):.2f}, max {max(ratios):.2f}")
            slow = [(m, t) for m, t in both if t.seconds > 1.0]
            if slow:
                r = [t.seconds / m.seconds for m, t in slow]
                print(f"   where {kind} needs > 1 s ({len(slow)}): median {statistics.median(r):.2f}, min {min(r):.2f}")
            rates = [m.expansion_rate / t.expansion_rate for m, t in both if m.expansion_rate and t.expansion_rate]
            if rates:
                print(f"   expansions per second, tamp/{kind}: median {statistics.median(rates):.2f}, "
                      f"min {min(rates):.2f}, max {max(rates):.2f} ({len(rates)} problems)")
            costs = [(m.cost, t.cost) for m, t in both if m.cost is not None and t.cost is not None]
            if name == "astar-lmcut":
                differ = [(m, t) for m, t in costs if m != t]
                print(f"   optimal costs equal on {len(costs) - len(differ)}/{len(costs)}")


# The start-up budget (issue 18): `tamp plan` on a tiny task within this wall time and this
# multiple of pyperplan's on the same task in the same run.
STARTUP_BUDGET_SECONDS = 0.1
STARTUP_BUDGET_RATIO = 2.0
TINY_TASK = ROOT / "tests" / "data" / "gripper"


def startup(runs: int = 10) -> None:
    """Wall-clock and CPU time of whole processes on a tiny task (gripper p01), interleaved so that
    a busy machine slows every planner alike; the median of `runs`, against the start-up budget.
    The task is copied to a scratch folder first: pyperplan writes its plan beside the problem file."""
    import resource

    with tempfile.TemporaryDirectory() as tmp:
        for name in ("domain.pddl", "p01.pddl"):
            shutil.copy(TINY_TASK / name, Path(tmp) / name)
        domain, problem = str(Path(tmp) / "domain.pddl"), str(Path(tmp) / "p01.pddl")
        cmds = {"python -c pass": [PYTHON, "-c", "pass"],
                "tamp plan gripper/p01": [PYTHON, "-m", "tampcli", "plan", domain, problem]}
        pp = pyperplan_command()
        if pp:
            cmds["pyperplan gripper/p01"] = [*pp, domain, problem]
        wall: dict[str, list[float]] = {label: [] for label in cmds}
        cpu: dict[str, list[float]] = {label: [] for label in cmds}
        for _ in range(runs):
            for label, cmd in cmds.items():
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                code, text, seconds, peak = timed(cmd, 60, tmp)
                if code != 0:
                    sys.exit(f"{label} failed ({code}):\n{text}")
                wall[label].append(seconds)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu[label].append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    print(f"\n== start-up (median of {runs} runs, interleaved)")
    for label in cmds:
        print(f"  {label:28s} wall {statistics.median(wall[label]):.3f} s   cpu {statistics.median(cpu[label]):.3f} s")
    tamp = statistics.median(wall["tamp plan gripper/p01"])
    verdict = "within" if tamp <= STARTUP_BUDGET_SECONDS else "OVER"
    line = f"  budget: tamp plan {tamp:.3f} s ({verdict} {STARTUP_BUDGET_SECONDS} s)"
    if pp:
        ratio = tamp / statistics.median(wall["pyperplan gripper/p01"])
        verdict = "within" if ratio <= STARTUP_BUDGET_RATIO else "OVER"
        line += f", {ratio:.2f}x pyperplan's ({verdict} {STARTUP_BUDGET_RATIO:g}x)"
    else:
        line += ", pyperplan not installed (make peers): no ratio"
    print(line)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--suite", action="append", choices=sorted(SUITES), help="suite(s) to run (default: all)")
    parser.add_argument("--domains", help="comma-separated domain names")
    parser.add_argument("--problems", help="comma-separated problem names (p01,p02)")
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--startup", action="store_true", help="only measure start-up times")
    parser.add_argument("--peers", help="comma-separated peers to run (pyperplan, fd, mimir; default: every one "
                                        "the suite has)")
    parser.add_argument("--every-problem", action="store_true",
                        help="astar-lmcut: also problems whose optimum FD did not prove (fd-reference.tsv)")
    args = parser.parse_args(argv)
    os.environ.setdefault("PYTHONHASHSEED", "0")
    # peers installed from wheels have their bytecode compiled; an editable tamp under
    # PYTHONDONTWRITEBYTECODE would compile every module it imports in every timed run, as `make install` does once
    subprocess.run([PYTHON, "-m", "compileall", "-q", str(ROOT / "tampcli")], check=True, stdout=subprocess.DEVNULL)
    startup()
    if args.startup:
        return
    if not BENCHMARKS.exists():
        sys.exit(f"no benchmarks at {BENCHMARKS}")
    domains = args.domains.split(",") if args.domains else None
    names = args.problems.split(",") if args.problems else None
    only_peers = set(args.peers.split(",")) if args.peers else None
    for name in args.suite or list(SUITES):
        suite(name, domains, names, args.time_limit, args.every_problem, only_peers)


if __name__ == "__main__":
    main()
