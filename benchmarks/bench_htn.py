"""HTN planners on ../shared/benchmarks/htn: parse and check, coverage and times, verified plans.

Every problem is first parsed and checked (the front end must accept all of them), then solved
in a child process with a time limit (default 60 s), and every plan is checked by tamp's HTN
verifier. Prints, per domain, problems solved, verified plans and times, then the coverage of
the total-order and partial-order (*-po) tracks against the targets (all of the total-order,
80% of the partial-order problems). With --peer, the aries planner of unified-planning
(`pip install up-aries`; benchmark-only) is run on the same problems with the same limit, and
the ratio of times on the problems both solve is printed.

    python benchmarks/bench_htn.py [--limit 60] [--planner auto] [--domains transport pcp-po]
                                   [--peer] [--peer-problems 2] [--check-only] [--no-split]
"""
from __future__ import annotations

import argparse
import math
import multiprocessing as mp
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
SHARED = ROOT.parent / "shared" / "benchmarks" / "htn"
TARGET_TO, TARGET_PO = 1.0, 0.8
GRACE_S = 15.0   # beyond the limit before a child process is killed (parse and ground are inside the limit)


def problems(domains=None):
    """(domain folder, domain file, problem file) for every problem, smallest first."""
    for ddir in sorted(p for p in SHARED.iterdir() if p.is_dir()):
        if domains and ddir.name not in domains:
            continue
        for prob in sorted(ddir.glob("*.hddl")):
            if "domain" in prob.stem:
                continue
            for dom in (ddir / f"domain-{prob.name}", ddir / "domain.hddl", ddir / f"{prob.stem}-domain.hddl"):
                if dom.exists():
                    yield ddir.name, dom, prob
                    break


def is_po(domain: str) -> bool:
    return domain.endswith("-po")


# --------------------------------------------------------------------------- children


def _solve_tamp(dom, prob, planner, limit, out, split=True):
    from tampcli.htn import load_htn, plan
    from tampcli.htn.ipc_format import read_plan
    from tampcli.validate.htn import verify_htn_plan

    start = time.perf_counter()
    outcome = plan(dom, prob, planner=planner, time_limit=limit, split=split)
    elapsed = time.perf_counter() - start
    valid = None
    if outcome.plan is not None:
        domain, problem, _ = load_htn(dom, prob)
        report = verify_htn_plan(domain, problem, read_plan(outcome.decomposition.to_ipc(), "plan"))
        valid = report.valid
    out.put({"status": outcome.status.value, "time": elapsed, "length": len(outcome.plan) if outcome.plan is not None else None,
             "valid": valid, "planner": outcome.planner})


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
    for track, target, test in (("total-order", TARGET_TO, lambda d: not is_po(d)),
                                ("partial-order", TARGET_PO, is_po)):
        items = [r for r in rows if test(r["domain"])]
        if not items:
            continue
        solved = sum(1 for r in items if r["tamp"]["status"] == "solved")
        share = solved / len(items)
        mark = "meets" if share >= target else "BELOW"
        print(f"{track}: {solved}/{len(items)} solved ({100 * share:.0f}%; target {100 * target:.0f}%: {mark})")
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
    args = ap.parse_args(argv)
    if not SHARED.is_dir():
        print(f"no benchmarks at {SHARED}")
        return 1
    selected = list(problems(args.domains))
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
        row = {"domain": name, "problem": prob.stem}
        row["tamp"] = run_child(_solve_tamp, (dom, prob, args.planner, args.limit), args.limit,
                                split=not args.no_split)
        k = seen_per_domain[name] = seen_per_domain.get(name, 0) + 1
        if peer and (args.peer_problems == 0 or k <= args.peer_problems):
            row["peer"] = run_child(_solve_aries, (dom, prob, args.limit), args.limit)
        t = row["tamp"]
        extra = f"  aries {row['peer']['status']} {row['peer']['time']:.2f}s" if "peer" in row else ""
        print(f"{name}/{prob.stem}: {t['status']} {t['time']:.2f}s {t.get('planner', '')} "
              f"len={t.get('length')} valid={t.get('valid')}{extra}", flush=True)
        rows.append(row)
    summarise(rows, peer)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
