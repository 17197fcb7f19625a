"""Fuzz `tamp validate` and `tamp replay` with mutated run files.

Run files of four kinds (classical with states, HTN, streams, robot) are planned once; each
mutant changes one message, metadata value, attached file or attachment name and is written
again with valid checksums (tests/security/run_mutations.py), then both commands run on it in
this process under a wall limit. Every exit code must be a documented one other than 30, no
command may run past the limit, and nothing may escape as an exception.

    python benchmarks/fuzz_runs.py [CASES] [--seed N]      # default 1,000 mutants
"""
from __future__ import annotations

import argparse
import collections
import random
import signal
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "tests" / "security")]

import run_mutations  # noqa: E402

from tampcli import exitcodes  # noqa: E402
from tampcli.cli import main  # noqa: E402

LIMIT = 30           # seconds one command may take on one mutant
DOCUMENTED = {code for code, _ in exitcodes.TABLE} - {exitcodes.CRITICAL_ERROR}
# (kind, share of the mutants, how `tamp plan` makes the run, the replay options)
SEEDS = [
    ("classical", 5, ["tests/data/depots/domain.pddl", "tests/data/depots/p01.pddl", "--trace"], []),
    ("htn", 2, ["examples/htn-coffee/domain.hddl", "examples/htn-coffee/problem.hddl"], []),
    ("streams", 2, ["examples/continuous-blocks/domain.pddl", "examples/continuous-blocks/problem.pddl",
                    "--seed", "0"], []),
    ("robot", 1, ["examples/kitchen/domain.pddl", "examples/kitchen/problem.pddl", "--seed", "0"], ["--no-physics"]),
]


class Hang(Exception):
    pass


def _alarm(signum, frame):
    raise Hang


def run(args: list[str]) -> tuple[int | str, float]:
    """One command in this process: its exit code (or 'hang', or the exception that escaped), and its time."""
    start = time.perf_counter()
    signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(LIMIT)
    try:
        main(args)
        code: int | str = 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 0
    except Hang:
        code = "hang"
    except BaseException as exc:  # noqa: BLE001  (a crash is what we are looking for)
        code = f"escaped {type(exc).__name__}: {exc}"
    finally:
        signal.alarm(0)
    return code, time.perf_counter() - start


def plan_seeds(folder: Path, kinds: set[str]) -> dict[str, bytes]:
    seeds = {}
    for kind, _, plan_args, _ in SEEDS:
        if kind not in kinds:
            continue
        out = folder / f"{kind}.mcap"
        code, _ = run(["plan", *[str(ROOT / a) if a.endswith((".pddl", ".hddl")) else a for a in plan_args],
                       "-q", "-o", str(out)])
        if code != 0:
            sys.exit(f"could not plan the {kind} seed run (exit {code})")
        seeds[kind] = out.read_bytes()
    return seeds


def fuzz(cases: int, seed: int, kinds: set[str], quiet: bool = False, keep: Path | None = None) -> dict:
    """Mutants over the seed runs: counts of exit codes, and the failures (exit 30, hangs, escapes)."""
    import contextlib
    import io

    rnd = random.Random(seed)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            seeds = plan_seeds(folder, kinds)
        parts = {k: run_mutations.read_records(v) for k, v in seeds.items()}
        weights = [(k, w, r) for k, w, _, r in SEEDS if k in seeds]
        codes: collections.Counter = collections.Counter()
        failures = []
        slowest = 0.0
        for n in range(cases):
            kind, _, replay_options = rnd.choices(weights, weights=[w for _, w, _ in weights])[0]
            mutant, what = run_mutations.mutate(parts[kind], rnd)
            path = folder / f"mutant-{n}.mcap"
            path.write_bytes(run_mutations.write_records(mutant))
            verdicts = {}
            for command in (["validate", str(path)], ["replay", str(path), *replay_options]):
                sink = io.StringIO()
                with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(sink):
                    code, took = run(command)
                slowest = max(slowest, took)
                codes[(command[0], code if isinstance(code, int) else "failure")] += 1
                verdicts[command[0]] = code
                if command[0] == "replay" and kind != "robot" and verdicts["validate"] == 0 and code != 0:
                    code = f"replay refuses (exit {code}) a run validate accepts"
                if not isinstance(code, int) or code not in DOCUMENTED:
                    failures.append((n, kind, what, command[0], code, sink.getvalue().strip()[-400:]))
                    if keep is not None:
                        keep.mkdir(parents=True, exist_ok=True)
                        (keep / path.name).write_bytes(path.read_bytes())
            path.unlink()
            if not quiet and (n + 1) % 100 == 0:
                print(f"  {n + 1} mutants, {len(failures)} failures", file=sys.stderr)
    return {"codes": codes, "failures": failures, "slowest": slowest}


def main_cli() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", type=int, nargs="?", default=1000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--kinds", default="classical,htn,streams,robot")
    parser.add_argument("--keep", type=Path, help="copy each failing mutant into this folder")
    args = parser.parse_args()
    start = time.perf_counter()
    result = fuzz(args.cases, args.seed, set(args.kinds.split(",")), keep=args.keep)
    print(f"fuzz_runs: {args.cases} mutants (seed {args.seed}), {2 * args.cases} commands in "
          f"{time.perf_counter() - start:.0f} s; slowest command {result['slowest']:.1f} s (limit {LIMIT} s)")
    for (command, code), count in sorted(result["codes"].items(), key=str):
        print(f"  {command:<9} exit {code!s:<8} {count}")
    exit30 = sum(1 for f in result["failures"] if f[4] == exitcodes.CRITICAL_ERROR)
    hangs = sum(1 for f in result["failures"] if f[4] == "hang")
    print(f"  exit 30: {exit30}   hangs: {hangs}   other failures: {len(result['failures']) - exit30 - hangs}")
    for n, kind, what, command, code, err in result["failures"][:40]:
        print(f"  mutant {n} ({kind}, {what}) {command}: {code}\n      {err.splitlines()[-1] if err else ''}")
    return 1 if result["failures"] else 0


if __name__ == "__main__":
    sys.exit(main_cli())
