"""HTN planners on ../shared/benchmarks/htn: parse and check, coverage and times, verified plans.

Every problem is first parsed and checked (the front end must accept all of them), then solved
in a child process with a time limit (default 60 s), and every plan is checked by tamp's HTN
verifier. Prints, per domain, problems solved, verified plans and times, then the coverage of
the total-order and partial-order (*-po) tracks against the targets (all of the total-order,
80% of the partial-order problems). With --peer, the aries planner of unified-planning
(`pip install up-aries`; benchmark-only) is run on the same problems with the same limit, and
the ratio of times on the problems both solve is printed.

With --race, the total-order problems are raced against Lilotane instead (a lifted SAT-based
total-order HTN planner, IPC 2020 runner-up; github.com/domschrei/lilotane, built by hand beside
the project following its README; figures in docs/performance.md): both run as commands
(`tamp plan`, `lilotane`) under the same wall-clock limit, and both plans are judged by the IPC
2020 verifier (pandaPIparser -v). Skipped with a message when either binary is absent. --folder
takes another tree of HTN domains (the IPC 2020 domains repository's total-order/ folder, say),
--first N the first N problems of each domain, --spread N N problems of each domain spaced evenly
(the first, then every len/N-th: small and large problems alike). With --own-time the race also takes each planner's
own time, without its process's start and exit: tamp's parse, grounding and search timings (its
--json document) against the time Lilotane's log gives for its solution (its verbosity 2 log's
timestamps count from its start); both are wall clock inside the process.

With --phases, each total-order problem is planned in a fresh interpreter split into the phases of
a `tamp plan` run, in process CPU time: interpreter start (up to the first line of the child),
imports (every module a `tamp plan` of that problem imports, found by running one first), parse
and check, planning (as `auto` plans: the lifted planners, then grounding and the grounded planners
if they find no plan), output (the plan text in the files' spelling); "rest" is the whole `tamp
plan` command's CPU (run as the race runs it) less the sum, i.e. reading the command line and the
interpreter's exit (an HTN plan under a time limit alone has no supervising fork). Prints the
median of each phase.

    python benchmarks/bench_htn.py [--limit 60] [--planner auto] [--domains transport pcp-po]
                                   [--peer] [--peer-problems 2] [--check-only] [--no-split] [--bottom-up]
    python benchmarks/bench_htn.py --race [--limit 30] [--lilotane PATH] [--verifier PATH] [--folder DIR]
                                   [--first N | --spread N] [--own-time]
    python benchmarks/bench_htn.py --phases [--limit 30] [--folder DIR] [--first N] [--domains ...]
"""
from __future__ import annotations

import argparse
import json
import math
import multiprocessing as mp
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))
from check_htn_verifier import verify  # noqa: E402
from shared_folder import shared_benchmarks  # noqa: E402
from tampcli.bench.suite import domain_of  # noqa: E402

# ../shared beside the checkout (a worktree under /work/wt finds it one level further up)
SHARED = shared_benchmarks("htn")
LILOTANE = Path(os.environ.get("TAMP_LILOTANE", "/work/peers/lilotane/build/lilotane"))
VERIFIER = Path(os.environ.get("TAMP_HTN_VERIFIER", "/work/peers/pandaPIparser/pandaPIparser"))
TARGET_TO, TARGET_PO = 1.0, 0.8
ANSI = re.compile(r"\x1b\[[0-9;]*m")
STAMP = re.compile(r"\s*(\d+\.\d+) ")     # a Lilotane log line: "0.017 Found a solution at layer 3."
GRACE_S = 15.0   # beyond the limit before a child process is killed (parse and ground are inside the limit)


def problems(domains=None, folder=SHARED):
    """(domain folder, domain file, problem file) for every problem, smallest first."""
    for ddir in sorted(p for p in folder.iterdir() if p.is_dir()):
        if domains and ddir.name not in domains:
            continue
        for prob in sorted(ddir.glob("*.hddl")):
            if "domain" in prob.stem:
                continue
            dom = domain_of(str(prob))      # domain-pNN, pNN-domain or the folder's, as `tamp bench` finds it
            if dom is not None:
                yield ddir.name, Path(dom), prob


def spread(selected, n: int) -> list:
    """n problems of each domain at positions 0, 1/n, 2/n, ... of its sorted list: small and large alike."""
    by_domain: dict[str, list] = {}
    for item in selected:
        by_domain.setdefault(item[0], []).append(item)
    return [items[k * len(items) // n] for items in by_domain.values() for k in range(min(n, len(items)))]


def is_po(domain: str, domain_file: Path | None = None) -> bool:
    """A partial-order problem: ../shared names its domains *-po, the IPC 2020 repository keeps
    them under partial-order/."""
    return domain.endswith("-po") or (domain_file is not None and "partial-order" in domain_file.parts)


# --------------------------------------------------------------------------- children


def _solve_tamp(dom, prob, planner, limit, out, split=True, top_down=True):
    from tampcli.commands.error_handling import RECURSION_LIMIT
    from tampcli.htn import load_htn, plan
    from tampcli.htn.ipc_format import read_plan, write_plan
    from tampcli.validate.htn import verify_htn_plan

    sys.setrecursionlimit(RECURSION_LIMIT)   # as `tamp plan` does: a deep decomposition's plan text recurses
    start = time.perf_counter()
    outcome = plan(dom, prob, planner=planner, time_limit=limit, split=split, top_down=top_down)
    elapsed = time.perf_counter() - start
    valid = None
    if outcome.plan is not None:
        domain, problem, _ = load_htn(dom, prob)
        report = verify_htn_plan(domain, problem, read_plan(write_plan(outcome.decomposition), "plan"))
        valid = report.valid
    out.put({"status": outcome.status.value, "time": elapsed, "length": len(outcome.plan) if outcome.plan is not None else None,
             "valid": valid, "planner": outcome.planner, "ground_s": outcome.statistics.get("ground_s"),
             "methods": outcome.statistics.get("methods"), "actions": outcome.statistics.get("actions")})


def _solve_aries(dom, prob, limit, out):
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner, get_environment

    get_environment().credits_stream = None
    start = time.perf_counter()
    try:
        problem = PDDLReader().parse_problem(str(dom), str(prob))
        with OneshotPlanner(name="aries") as planner:
            result = planner.solve(problem, timeout=limit)
    except Exception as exc:  # a peer's failure is a figure, not a reason to stop
        out.put({"status": f"error ({type(exc).__name__})", "time": time.perf_counter() - start})
        return
    elapsed = time.perf_counter() - start
    solved = result.status.name.startswith("SOLVED")
    out.put({"status": "solved" if solved else result.status.name.lower(), "time": elapsed,
             "length": len(result.plan.action_plan.actions) if solved and result.plan is not None else None})


def run_child(target, args, limit, **kwargs) -> dict:
    """Run one solver in a fresh process; a child that overstays its limit is killed."""
    out = mp.Queue()
    proc = mp.Process(target=target, args=(*args, out), kwargs=kwargs)
    start = time.perf_counter()
    proc.start()
    proc.join(limit + GRACE_S)
    if proc.is_alive():
        proc.kill()
        proc.join()
        return {"status": "killed", "time": time.perf_counter() - start}
    if out.empty():
        return {"status": f"crashed (exit {proc.exitcode})", "time": time.perf_counter() - start}
    return out.get()


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _timed_command(command, limit, plan_file: Path, extract=None) -> dict:
    """Run one planner command with a wall-clock limit; the plan goes to plan_file. "cpu" is the
    command's user + system time (what counts on a shared machine)."""
    start, cpu = time.perf_counter(), _children_cpu()
    try:
        run = subprocess.run(command, capture_output=True, text=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return {"status": "timeout", "time": time.perf_counter() - start, "cpu": _children_cpu() - cpu}
    result = {"time": time.perf_counter() - start, "cpu": _children_cpu() - cpu}
    if extract is not None:
        own = extract(run.stdout, plan_file)
        if own is not None:
            result["own"] = own
    if not plan_file.exists() or not plan_file.read_text().strip():
        return {**result, "status": f"no plan (exit {run.returncode})"}
    return {**result, "status": "solved"}


def _lilotane_plan(stdout: str, plan_file: Path) -> float | None:
    """Lilotane prints its plan between the lines '==>' and '<=='; at verbosity 2 each line of its
    log starts with the seconds since it started: the last one before the plan is its own time."""
    lines = [ANSI.sub("", line) for line in stdout.splitlines()]
    if "==>" not in lines or "<==" not in lines:
        return None
    begin = lines.index("==>")
    plan_file.write_text("\n".join(lines[begin:lines.index("<==") + 1]) + "\n")
    stamps = [float(m.group(1)) for line in lines[:begin] if (m := STAMP.match(line))]
    return stamps[-1] if stamps else None


def _tamp_json_plan(stdout: str, plan_file: Path) -> float | None:
    """tamp plan --json: the plan text into plan_file; its own time is parse + ground + search."""
    try:
        document = json.loads(stdout)
    except ValueError:
        return None
    if document.get("plan_text"):
        plan_file.write_text(document["plan_text"])
    return sum(v for v in document.get("timings", {}).values() if v is not None) or None


def race_lilotane(selected, limit, planner, lilotane: Path, verifier: Path, own_time: bool = False) -> None:
    """tamp plan against Lilotane on the total-order problems, same limit, both plans verified;
    with own_time, each planner's own time as well (tamp --json, Lilotane's log)."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, dom, prob in selected:
            if is_po(name, dom):
                continue
            row = {"domain": name, "problem": prob.stem}
            commands = {
                "tamp": ([sys.executable, "-m", "tampcli", "plan", str(dom), str(prob), "--planner", planner,
                          "--time-limit", str(limit), *(["--json"] if own_time else ["-q"])],
                         _tamp_json_plan if own_time else None),
                "lilotane": ([str(lilotane), str(dom), str(prob), f"-v={2 if own_time else 0}", "-co=0"],
                             _lilotane_plan),
            }
            for who, (command, extract) in commands.items():
                plan_file = Path(tmp) / f"{who}.plan"
                plan_file.unlink(missing_ok=True)
                if who == "tamp" and not own_time:
                    command = [*command, "--plan-file", str(plan_file)]
                result = _timed_command(command, limit + (GRACE_S if who == "tamp" else 0), plan_file, extract)
                if result["status"] == "solved" and result["time"] > limit:
                    result["status"] = "timeout"
                if result["status"] == "solved":
                    result["valid"], result["why"] = verify(str(verifier), dom, prob, plan_file)
                    if result["valid"] is False:
                        result["status"] = "rejected"
                row[who] = result
            print(f"{name}/{prob.stem}: " + "  ".join(
                f"{who} {row[who]['status']} {row[who]['time']:.2f}s (cpu {row[who]['cpu']:.2f}s)"
                for who in ("tamp", "lilotane")), flush=True)
            rows.append(row)
    summarise_race(rows, limit)
    if own_time:
        summarise_own_time(rows)


def summarise_own_time(rows) -> None:
    """Median own times (no process start or exit) over the problems both solve, by domain."""
    print(f"\n{'domain':28} {'both':>5} {'tamp own s':>11} {'lilo own s':>11} {'ratio':>6} {'tamp faster on':>15}")
    by_domain: dict[str, list] = {}
    for r in rows:
        by_domain.setdefault(r["domain"], []).append(r)
    for domain, items in [*by_domain.items(), ("all", rows)]:
        both = [r for r in items if r["tamp"]["status"] == r["lilotane"]["status"] == "solved"
                and "own" in r["tamp"] and "own" in r["lilotane"]]
        if not both:
            continue
        ratios = [r["tamp"]["own"] / max(r["lilotane"]["own"], 1e-3) for r in both]
        faster = sum(1 for r in both if r["tamp"]["own"] < r["lilotane"]["own"])
        print(f"{domain:28} {len(both):>5} {statistics.median(r['tamp']['own'] for r in both):>11.3f} "
              f"{statistics.median(r['lilotane']['own'] for r in both):>11.3f} "
              f"{statistics.median(ratios):>5.2g}x {faster:>9}/{len(both)}")
    print("own time: wall clock inside each process (tamp: parse + ground + search of its --json timings; "
          "Lilotane: its log's last timestamp before the plan); ratio: median of tamp / lilotane (floor 1 ms)")


def summarise_race(rows, limit) -> None:
    print(f"\n{'domain':28} {'tamp':>7} {'lilotane':>9} {'both':>5} {'tamp cpu s':>11} {'lilo cpu s':>11} "
          f"{'ratio':>6} {'wall':>6}")
    by_domain: dict[str, list] = {}
    for r in rows:
        by_domain.setdefault(r["domain"], []).append(r)
    for domain, items in [*by_domain.items(), ("all", rows)]:
        both = [r for r in items if r["tamp"]["status"] == r["lilotane"]["status"] == "solved"]
        solved = {who: sum(1 for r in items if r[who]["status"] == "solved") for who in ("tamp", "lilotane")}
        ratio = {key: [r["tamp"][key] / max(r["lilotane"][key], 1e-2) for r in both] for key in ("cpu", "time")}
        med = {who: statistics.median(r[who]["cpu"] for r in both) if both else None for who in ("tamp", "lilotane")}
        print(f"{domain:28} {solved['tamp']:>3}/{len(items):<3} {solved['lilotane']:>5}/{len(items):<3} {len(both):>5} "
              f"{_fmt(med['tamp']):>11} {_fmt(med['lilotane']):>11} " + " ".join(
                  f"{(f'{statistics.median(ratio[key]):.2g}x' if both else '-'):>6}" for key in ("cpu", "time")))
    both = [r for r in rows if r["tamp"]["status"] == r["lilotane"]["status"] == "solved"]
    if both:
        faster = sum(1 for r in both if r["tamp"]["cpu"] < r["lilotane"]["cpu"])
        dear = [r for r in both if r["lilotane"]["cpu"] >= 0.5]
        print(f"the command faster on {faster} of {len(both)}" + (
            f"; where Lilotane needs 0.5 s or more ({len(dear)}): "
            f"{statistics.median(r['tamp']['cpu'] / r['lilotane']['cpu'] for r in dear):.2g}x" if dear else ""))
    rejected = [(r["domain"], r["problem"], who, r[who]["why"]) for r in rows for who in ("tamp", "lilotane")
                if r[who]["status"] == "rejected"]
    print(f"limit {limit:g} s (wall clock, whole command); ratio: median of tamp / lilotane over the problems both "
          f"solve, of CPU time (user + system, floor 0.01 s) and of wall time; plans rejected by the IPC verifier: "
          f"{len(rejected)}")
    for domain, problem, who, why in rejected:
        print(f"  REJECTED ({who}) {domain}/{problem}: {why[:160]}")
    for r in rows:
        for who in ("tamp", "lilotane"):
            if r[who]["status"] == "solved" and r[who].get("valid") is None:
                print(f"  NOT JUDGED ({who}) {r['domain']}/{r['problem']}: {r[who]['why']}")


# --------------------------------------------------------------------------- phases of tamp plan

# The child of --phases: argv is limit, domain, problem, then the modules to import first
PHASES_CHILD = """
import time
interpreter = time.process_time()
import gc, importlib, json, sys
limit, dom, prob, modules = float(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4:]
own = time.process_time() - interpreter     # this child's own imports: in no phase
for name in modules:
    importlib.import_module(name)
t = [interpreter, time.process_time() - own]
from tampcli.htn.load import load_htn
from tampcli.htn.planners import plan_loaded
from tampcli.htn.ipc_format import write_plan
from tampcli.lang import read_sources
from tampcli.lang.spelling import original_spellings
domain, problem, _ = load_htn(dom, prob)
t.append(time.process_time())
outcome = plan_loaded(domain, problem, "auto", limit)
t.append(time.process_time())
if outcome.decomposition is not None:
    write_plan(outcome.decomposition, original_spellings(*read_sources(dom, prob).values()))
t.append(time.process_time())
t[2:] = [x - own for x in t[2:]]
print(json.dumps({"status": outcome.status.value, "cpu": [b - a for a, b in zip([0.0, *t], t)],
                  "own": own}))
gc.freeze()     # the exit as `tamp plan` ends (tampcli/commands/error_handling.py run_to_exit)
"""
# The probe: a `tamp plan` in-process that prints the modules it imported
PROBE_CHILD = """
import json, sys
from tampcli.cli import main
try:
    main(sys.argv[1:])
finally:
    print(json.dumps(sorted(sys.modules)), file=sys.__stderr__)
"""
PHASES = ("interpreter", "imports", "parse", "plan", "output")


def phases(selected, limit) -> None:
    """Per problem, the CPU of each phase of `tamp plan` (PHASES_CHILD), and their medians."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, dom, prob in selected:
            if is_po(name, dom):
                continue
            plan_file = Path(tmp) / "tamp.plan"
            command = ["plan", str(dom), str(prob), "-q", "--time-limit", str(limit), "--plan-file", str(plan_file)]
            probe = subprocess.run([sys.executable, "-c", PROBE_CHILD, *command], capture_output=True, text=True,
                                   env=env, cwd=tmp, timeout=limit + GRACE_S)
            modules = [m for m in json.loads(probe.stderr.strip().splitlines()[-1]) if m not in sys.builtin_module_names]
            plan_file.unlink(missing_ok=True)
            whole = _timed_command([sys.executable, "-m", "tampcli", *command], limit + GRACE_S, plan_file)
            start = _children_cpu()
            child = subprocess.run([sys.executable, "-c", PHASES_CHILD, str(limit), str(dom), str(prob), *modules],
                                   capture_output=True, text=True, env=env, cwd=tmp, timeout=limit + GRACE_S)
            child_cpu = _children_cpu() - start
            out = json.loads(child.stdout.strip().splitlines()[-1])
            cpu = dict(zip(PHASES, out["cpu"]))
            cpu["rest"] = whole["cpu"] - sum(cpu.values())
            cpu["exit"] = child_cpu - sum(out["cpu"]) - out["own"]
            cpu["whole"] = whole["cpu"]
            rows.append({"domain": name, "problem": prob.stem, "status": out["status"], **cpu})
            print(f"{name}/{prob.stem}: {out['status']} " + " ".join(f"{k} {cpu[k]:.3f}" for k in cpu), flush=True)
    solved = [r for r in rows if r["status"] == "solved"]
    print(f"\nmedian CPU s over the {len(solved)} of {len(rows)} problems solved (exit: the phases child's own, "
          f"after its output):")
    for key in (*PHASES, "rest", "exit", "whole"):
        print(f"  {key:12} {statistics.median(r[key] for r in solved):.4f}")
    planner = [r["parse"] + r["plan"] + r["output"] for r in solved]
    print(f"  {'parse..output':12} {statistics.median(planner):.4f}")
    print(f"  {'whole - interpreter':12} {statistics.median(r['whole'] - r['interpreter'] for r in solved):.4f}")


# --------------------------------------------------------------------------- phases


def check_all(selected) -> int:
    from tampcli.htn import load_htn
    from tampcli.lang.errors import SourceError

    failures = 0
    start = time.perf_counter()
    files = set()
    for name, dom, prob in selected:
        try:
            load_htn(dom, prob)
        except SourceError as exc:
            failures += 1
            print(f"  CHECK FAILED {name}/{prob.name}:\n{exc.render()}")
        files.update((dom, prob))
    print(f"parse + check: {len(files) - failures}/{len(files)} files of {len(selected)} problems accepted "
          f"in {time.perf_counter() - start:.1f} s")
    return failures


def _fmt(t):
    return "-" if t is None else f"{t:.2f}"


def summarise(rows, peer):
    print()
    header = f"{'domain':24} {'solved':>7} {'valid':>6} {'median s':>9} {'max s':>7} {'total s':>8}"
    if peer:
        header += f" {'aries':>7} {'aries s':>8}"
    print(header)
    by_domain: dict[str, list] = {}
    for r in rows:
        by_domain.setdefault(r["domain"], []).append(r)
    for domain, items in by_domain.items():
        solved = [r for r in items if r["tamp"]["status"] == "solved"]
        times = [r["tamp"]["time"] for r in solved]
        valid = sum(1 for r in solved if r["tamp"].get("valid"))
        line = (f"{domain:24} {len(solved):>3}/{len(items):<3} {valid:>6} "
                f"{_fmt(statistics.median(times) if times else None):>9} {_fmt(max(times) if times else None):>7} "
                f"{sum(r['tamp']['time'] for r in items):>8.1f}")
        if peer:
            ran = [r for r in items if r.get("peer")]
            psolved = [r for r in ran if r["peer"]["status"] == "solved"]
            line += f" {len(psolved):>3}/{len(ran):<3} {sum(r['peer']['time'] for r in ran):>8.1f}"
        print(line)
    for track, target, po in (("total-order", TARGET_TO, False), ("partial-order", TARGET_PO, True)):
        items = [r for r in rows if r["po"] == po]
        if not items:
            continue
        solved = sum(1 for r in items if r["tamp"]["status"] == "solved")
        share = solved / len(items)
        mark = "meets" if share >= target else "BELOW"
        proved = sum(1 for r in items if r["tamp"]["status"] == "unsolvable")
        proofs = f", {proved} proved to have no plan (exit 11)" if proved else ""
        print(f"{track}: {solved}/{len(items)} solved ({100 * share:.0f}%; target {100 * target:.0f}%: {mark}){proofs}")
    invalid = [r for r in rows if r["tamp"]["status"] == "solved" and not r["tamp"].get("valid")]
    print(f"plans verified: {sum(1 for r in rows if r['tamp'].get('valid'))}, invalid: {len(invalid)}")
    for r in invalid:
        print(f"  INVALID PLAN {r['domain']}/{r['problem']}")
    if peer:
        both = [r for r in rows if r.get("peer") and r["peer"]["status"] == "solved"
                and r["tamp"]["status"] == "solved"]
        ran = [r for r in rows if r.get("peer")]
        tamp_solved = sum(1 for r in ran if r["tamp"]["status"] == "solved")
        peer_solved = sum(1 for r in ran if r["peer"]["status"] == "solved")
        print(f"on the {len(ran)} problems given to aries: tamp solved {tamp_solved}, aries {peer_solved}")
        if both:
            ratios = [max(r["peer"]["time"], 1e-3) / max(r["tamp"]["time"], 1e-3) for r in both]
            geo = math.exp(sum(math.log(x) for x in ratios) / len(ratios))
            print(f"time ratio aries / tamp on the {len(both)} problems both solve: geometric mean {geo:.1f}x "
                  f"(min {min(ratios):.1f}x, max {max(ratios):.1f}x)")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--limit", type=float, default=60.0, help="seconds per problem (parse, ground and search)")
    ap.add_argument("--planner", default="auto")
    ap.add_argument("--domains", nargs="*", default=None)
    ap.add_argument("--peer", action="store_true", help="also run aries (up-aries) with the same limit")
    ap.add_argument("--peer-problems", type=int, default=2, metavar="N",
                    help="give aries the first N problems of each domain (0: all); it is slow on the larger ones")
    ap.add_argument("--check-only", action="store_true", help="only parse and check every file")
    ap.add_argument("--no-split", action="store_true",
                    help="ground without choice tasks (tampcli/htn/split.py), to measure what they bring")
    ap.add_argument("--bottom-up", action="store_true",
                    help="ground bottom up instead of from the initial network (tampcli/htn/topdown.py), to compare")
    ap.add_argument("--race", action="store_true",
                    help="race tamp plan against Lilotane on the total-order problems, plans verified by pandaPIparser")
    ap.add_argument("--phases", action="store_true",
                    help="split tamp plan's CPU time on the total-order problems into its phases (interpreter, imports, ...)")
    ap.add_argument("--lilotane", type=Path, default=LILOTANE, help="the Lilotane binary (env TAMP_LILOTANE)")
    ap.add_argument("--verifier", type=Path, default=VERIFIER, help="the pandaPIparser binary (env TAMP_HTN_VERIFIER)")
    ap.add_argument("--folder", type=Path, default=SHARED, help="a folder of HTN domain folders")
    ap.add_argument("--own-time", action="store_true",
                    help="--race: also each planner's own time, without its process's start and exit")
    ap.add_argument("--first", type=int, default=0, metavar="N", help="the first N problems of each domain (0: all)")
    ap.add_argument("--spread", type=int, default=0, metavar="N",
                    help="N problems of each domain spaced evenly through its sorted list, the first included (0: all)")
    args = ap.parse_args(argv)
    if not args.folder.is_dir():
        print(f"no benchmarks at {args.folder}")
        return 1
    selected = list(problems(args.domains, args.folder))
    if args.first:
        counts: dict[str, int] = {}
        kept = []
        for item in selected:
            counts[item[0]] = counts.get(item[0], 0) + 1
            if counts[item[0]] <= args.first:
                kept.append(item)
        selected = kept
    if args.spread:
        selected = spread(selected, args.spread)
    if args.phases:
        phases(selected, args.limit)
        return 0
    if args.race:
        missing = [str(p) for p in (args.lilotane, args.verifier) if not p.is_file()]
        if missing:
            print(f"no race against Lilotane: {', '.join(missing)} not found (Lilotane: github.com/domschrei/lilotane, "
                  f"built by hand following its README; the verifier: see benchmarks/check_htn_verifier.py)")
            return 0
        race_lilotane(selected, args.limit, args.planner, args.lilotane, args.verifier, args.own_time)
        return 0
    failures = check_all(selected)
    if args.check_only:
        return 1 if failures else 0
    peer = False
    if args.peer:
        try:
            import up_aries  # noqa: F401
            peer = True
        except ImportError:
            print("aries is not installed (pip install up-aries): no peer figures")
    rows = []
    seen_per_domain: dict[str, int] = {}
    for name, dom, prob in selected:
        row = {"domain": name, "problem": prob.stem, "po": is_po(name, dom)}
        row["tamp"] = run_child(_solve_tamp, (dom, prob, args.planner, args.limit), args.limit,
                                split=not args.no_split, top_down=not args.bottom_up)
        k = seen_per_domain[name] = seen_per_domain.get(name, 0) + 1
        if peer and (args.peer_problems == 0 or k <= args.peer_problems):
            row["peer"] = run_child(_solve_aries, (dom, prob, args.limit), args.limit)
        t = row["tamp"]
        extra = f"  aries {row['peer']['status']} {row['peer']['time']:.2f}s" if "peer" in row else ""
        grounding = f" ground={t['ground_s']:.2f}s methods={t['methods']} actions={t['actions']}" if t.get("ground_s") else ""
        print(f"{name}/{prob.stem}: {t['status']} {t['time']:.2f}s {t.get('planner', '')} "
              f"len={t.get('length')} valid={t.get('valid')}{grounding}{extra}", flush=True)
        rows.append(row)
    summarise(rows, peer)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
