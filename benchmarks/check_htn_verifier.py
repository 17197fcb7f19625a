"""tamp's HTN plans judged by the IPC 2020 HTN verifier (pandaPIparser -v), on ../shared/benchmarks/htn.

The verifier is not on the package registries; build it by hand beside the project and name it:

    git clone <pandaPIparser> && cd pandaPIparser && make        # needs g++, flex, bison, gengetopt
    python benchmarks/check_htn_verifier.py --verifier path/to/pandaPIparser [--time-limit 10]

Each problem is planned with `tamp plan` (the default HTN planner, under the time limit); each
plan tamp prints is given to the verifier, whose verdict is its last line ("Plan verification
result: true"). Prints the counts per domain and the first rejections with the verifier's reason.
"""
from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from shared_folder import shared_benchmarks
from tampcli.bench.suite import domain_of

ROOT = Path(__file__).resolve().parents[1]
SHARED = shared_benchmarks("htn")
ANSI = re.compile(r"\x1b\[[0-9;]*m")


def problems(folder: Path):
    """(domain folder, domain, problem): pNN.hddl with domain.hddl or domain-pNN.hddl, and the
    feature tests' NAME.hddl with NAME-domain.hddl."""
    for domain_dir in sorted(p for p in folder.iterdir() if p.is_dir()):
        for problem in sorted(domain_dir.glob("*.hddl")):
            if problem.stem.startswith("domain") or problem.stem.endswith("-domain"):
                continue
            domain = domain_of(str(problem))
            if domain is not None:
                yield domain_dir.name, Path(domain), problem


VERIFY_S = 120      # the verifier's own time on one plan, at most


def verify(verifier: str, domain: Path, problem: Path, plan: Path) -> tuple[bool | None, str]:
    """(accepted, why); accepted is None where the verifier did not finish in VERIFY_S (pandaPIparser
    on a long SharpSAT plan): the plan is then neither accepted nor rejected."""
    try:
        out = subprocess.run([verifier, "-v", str(domain), str(problem), str(plan)], capture_output=True, text=True,
                             timeout=VERIFY_S)
    except subprocess.TimeoutExpired:
        return None, f"the verifier did not finish in {VERIFY_S} s"
    lines = [ANSI.sub("", line) for line in (out.stdout + out.stderr).splitlines() if line.strip()]
    verdict = next((line for line in reversed(lines) if "Plan verification result" in line), "")
    reasons = [line for line in lines if line.rstrip().endswith("false")]
    return verdict.rstrip().endswith("true"), "; ".join(reasons[:3]) or (lines[-1] if lines else "no output")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--verifier", required=True, help="the pandaPIparser binary")
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--folder", type=Path, default=SHARED)
    args = parser.parse_args()
    counts: dict[str, Counter] = {}
    rejected = []
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for domain_name, domain, problem in problems(args.folder):
            plan = Path(tmp) / "plan.txt"
            plan.unlink(missing_ok=True)
            run = subprocess.run([sys.executable, "-m", "tampcli", "plan", str(domain), str(problem), "-q",
                                  "--time-limit", str(args.time_limit), "--plan-file", str(plan)],
                                 capture_output=True, text=True, timeout=args.time_limit * 4 + 30)
            c = counts.setdefault(domain_name, Counter())
            if run.returncode != 0 or not plan.exists():
                c["unsolved"] += 1
                continue
            ok, why = verify(args.verifier, domain, problem, plan)
            c["unjudged" if ok is None else "accepted" if ok else "rejected"] += 1
            if ok is False:
                rejected.append((domain_name, problem.name, why))
    total = sum(counts.values(), Counter())
    print(f"check_htn_verifier: {sum(total.values())} problems in {time.perf_counter() - start:.0f} s "
          f"(time limit {args.time_limit:g} s): {total['accepted']} plans accepted by the IPC 2020 verifier, "
          f"{total['rejected']} rejected, {total['unjudged']} not judged in {VERIFY_S} s, {total['unsolved']} unsolved")
    for name, c in sorted(counts.items()):
        print(f"  {name:<24} accepted {c['accepted']:>3}  rejected {c['rejected']:>3}  unsolved {c['unsolved']:>3}")
    for domain_name, problem, why in rejected[:20]:
        print(f"  REJECTED {domain_name}/{problem}: {why[:200]}")
    return 1 if rejected else 0


if __name__ == "__main__":
    sys.exit(main())
