"""Whether tamp's plans depend on Python's hash seed, on ../shared/benchmarks (classical and HTN).

    python benchmarks/check_hash_seeds.py [--kind htn|classical|both] [--per 2] [--seeds 1 2 3]
                                          [--planner NAME] [--time-limit 10] [--folder DIR]

Runs `tamp plan --json` on the first PER problems of each domain folder, once under each
PYTHONHASHSEED, and compares the status, the plan and the search's counts. A run that ended on
the clock (out of time) is compared by its status only: where its search stopped is the clock's.
Prints one line per problem and exits 1 if any problem's plan or counts differ.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

from shared_folder import shared_benchmarks
from tampcli.bench.suite import domain_of

ROOT = Path(__file__).resolve().parents[1]
EXTENSION = {"htn": ".hddl", "classical": ".pddl"}


def problems(folder: Path, extension: str, per: int):
    """(domain file, problem file) for the first `per` problems of each folder, each problem's domain
    found as `tamp bench` finds it (domain-pNN, pNN-domain, domain_pNN or the folder's domain)."""
    for sub in sorted(p for p in folder.iterdir() if p.is_dir()):
        found = [(domain, p) for p in sorted(sub.glob(f"*{extension}")) if "domain" not in p.name
                 if (domain := domain_of(str(p))) is not None]
        yield from ((Path(domain), p) for domain, p in found[:per])


def outcome(domain: Path, problem: Path, seed: str, planner: str | None, limit: float) -> tuple:
    """What a run under the hash seed gives: (status, counts and plan), counts None where out of time."""
    command = [sys.executable, "-m", "tampcli", "plan", str(domain), str(problem), "--json", "--time-limit", str(limit)]
    if planner:
        command += ["--planner", planner]
    result = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, timeout=limit + 30,
                            env={**os.environ, "PYTHONHASHSEED": seed})
    try:
        run = json.loads(result.stdout)
    except json.JSONDecodeError:
        return f"exit {result.returncode}", None
    if run["status"] == "out of time":
        return run["status"], None
    counts = {k: v for k, v in run["statistics"].items() if isinstance(v, int)}
    return run["status"], (run.get("planner"), json.dumps(counts, sort_keys=True), json.dumps(run["plan"]))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kind", choices=("htn", "classical", "both"), default="both")
    ap.add_argument("--folder", type=Path, help="a folder of domain folders (instead of the shared ones)")
    ap.add_argument("--per", type=int, default=2, help="problems per domain folder")
    ap.add_argument("--seeds", nargs="+", default=["1", "2", "3"])
    ap.add_argument("--planner", help="passed to tamp plan (default: its own)")
    ap.add_argument("--time-limit", type=float, default=10.0)
    args = ap.parse_args(argv)
    kinds = ("htn", "classical") if args.kind == "both" else (args.kind,)
    differ = checked = 0
    for kind in kinds:
        folder = args.folder or shared_benchmarks(kind)
        if not folder.is_dir():
            print(f"{folder}: not found (see benchmarks/shared_folder.py)")
            return 2
        for domain, problem in problems(folder, EXTENSION[kind], args.per):
            runs = [outcome(domain, problem, seed, args.planner, args.time_limit) for seed in args.seeds]
            same = len(set(runs)) == 1
            checked, differ = checked + 1, differ + (not same)
            shown = ", ".join(status + ("" if rest is None else f" {json.loads(rest[1]).get('expanded')}")
                              for status, rest in runs)
            print(f"{'same   ' if same else 'DIFFERS'} {problem.relative_to(folder)}: {shown}", flush=True)
    print(f"{differ} of {checked} problems differ across hash seeds {' '.join(args.seeds)}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
