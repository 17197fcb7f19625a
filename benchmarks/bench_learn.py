"""Learned samplers and learned heuristics against the hand-made ones (issue 25, docs/learning.md).

    python benchmarks/bench_learn.py samplers [--train 0-49] [--test 100-119] [--examples blocked,clean-and-cook]
    python benchmarks/bench_learn.py heuristic [--domains blocks,gripper,...] [--train 4] [--test 3]

samplers: plans every example with the hand-made samplers for the training seeds (`tamp plan -o`),
fits one model per example on those runs (`tamp learn`), then plans the test seeds with the
hand-made samplers and with `--sampler`: success, median stream calls and planning time of each,
and their ratio (target: >= 3x fewer stream calls on blocked and clean-and-cook at equal success).
Then blocked's model on a scene it never saw: examples/rearrange's `--two-obstacles` (an obstacle
added behind the target), for the --transfer seeds.

heuristic: per shared classical domain (../shared/benchmarks/classical), trains on its first
--train problems and tests on the --test problems after them, with greedy best-first search
(eager, preferred operators) under h_FF and under each --methods model: expansions, and per method
the geometric mean of learned / h_FF.

Every run is a `tamp` process (a fresh pybullet world each); the working files go to --work.
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_search import statistic  # noqa: E402
from shared_folder import shared_benchmarks  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SHARED = shared_benchmarks("classical")
EXAMPLES = ("blocked", "clean-and-cook")
CALL_RATIO = 3.0
DOMAINS = ("blocks", "gripper", "logistics00", "miconic-fulladl", "satellite", "depots", "rovers", "elevators")


def tamp(*args, time_limit: float = 120.0) -> tuple[int, str, float]:
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "tampcli", *map(str, args)], cwd=ROOT, capture_output=True,
                          text=True, timeout=time_limit + 30)
    return done.returncode, done.stdout + done.stderr, time.perf_counter() - start


def seeds(text: str) -> list[int]:
    low, _, high = text.partition("-")
    return list(range(int(low), int(high or low) + 1))


def plan_example(example: str, seed: int, work: Path, model: Path | None = None, record: bool = False,
                 time_limit: float = 60.0, folder: Path | None = None) -> dict:
    folder = folder or ROOT / "examples" / example
    args = ["plan", folder / "domain.pddl", folder / "problem.pddl", "--seed", seed, "--time-limit", time_limit]
    if model is not None:
        args += ["--sampler", model]
    run_file = work / f"{example}-{seed}.mcap"
    if record:
        args += ["-o", run_file]
    code, out, wall = tamp(*args, time_limit=time_limit)
    planning = statistic(out, "time")
    return {"solved": code == 0, "calls": statistic(out, "samples"), "time": wall if planning is None else planning,
            "run": run_file if record and code == 0 else None}


def samplers(args) -> int:
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    rows, met = [], True
    cases = [(example, example, None, seeds(args.test)) for example in args.examples.split(",")]
    if "blocked" in args.examples.split(",") and args.transfer:
        # a scene blocked's model never saw: the target between two obstacles (examples/rearrange)
        two = work / "two-obstacles"
        subprocess.run([sys.executable, ROOT / "examples" / "rearrange" / "generate.py", "--two-obstacles", two],
                       check=True, capture_output=True)
        cases.append(("two-obstacles", "blocked", two, seeds(args.transfer)))
    for example, trained, folder, test_seeds in cases:
        model = work / f"{trained}-sampler.json"
        if not model.is_file():
            runs = [work / f"{trained}-{s}.mcap" if (work / f"{trained}-{s}.mcap").is_file()      # from before
                    else plan_example(trained, s, work, record=True)["run"] for s in seeds(args.train)]
            code, out, _ = tamp("learn", *[r for r in runs if r], "-o", model)
            print(out.strip(), file=sys.stderr)
            if code != 0:
                return 1
        results = {}
        for label, used in (("hand-made", None), ("learned", model)):
            runs = [plan_example(example, s, work, used, folder=folder) for s in test_seeds]
            solved = [r for r in runs if r["solved"]]
            results[label] = {"solved": len(solved), "runs": len(runs),
                              "calls": statistics.median(r["calls"] for r in solved) if solved else None,
                              "mean_calls": statistics.mean(r["calls"] for r in solved) if solved else None,
                              "time": statistics.median(r["time"] for r in solved) if solved else None}
        hand, learned = results["hand-made"], results["learned"]
        ratio = hand["calls"] / learned["calls"] if hand["calls"] and learned["calls"] else None
        ok = ratio is not None and ratio >= CALL_RATIO and learned["solved"] >= hand["solved"]
        met &= ok or folder is not None         # the target is the examples'; the new scene is reported
        rows.append((example, hand, learned, ratio, ok))
    print(f"{'example':16} {'sampler':10} {'solved':>7} {'calls (median)':>15} {'calls (mean)':>13} {'time (s)':>9}")
    for example, hand, learned, ratio, ok in rows:
        for label, r in (("hand-made", hand), ("learned", learned)):
            print(f"{example:16} {label:10} {r['solved']:>3}/{r['runs']:<3} {r['calls'] or 0:>15.1f} "
                  f"{r['mean_calls'] or 0:>13.1f} {r['time'] or 0:>9.3f}")
        print(f"{example:16} {'ratio':10} {'':7} {ratio or 0:>15.2f}x  target >= {CALL_RATIO:g}x: "
              f"{'met' if ok else 'missed'}")
    if args.json:
        Path(args.json).write_text(json.dumps([{"example": e, "hand_made": h, "learned": l, "ratio": r}
                                               for e, h, l, r, _ in rows], indent=1, default=str))
    return 0 if met else 1


def search_stats(domain: Path, problem: Path, heuristic: str, time_limit: float) -> dict:
    code, out, wall = tamp("plan", domain, problem, "-p", "gbfs", "-H", heuristic, "--preferred",
                           "--time-limit", time_limit, time_limit=time_limit)
    search_time = statistic(out, "search time")
    return {"solved": code == 0, "expansions": statistic(out, "expanded"), "length": statistic(out, "plan length"),
            "time": wall if search_time is None else search_time, "code": code}


def heuristic(args) -> int:
    """Per domain and test problem: h_FF's expansions and each --methods model's (trained by `tamp learn
    --heuristic --method M`); then per method the geometric mean of learned / h_FF and the count of
    problems with fewer and more expansions."""
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    methods = args.methods.split(",")
    print(f"{'domain':16} {'problem':8} {'h_FF':>8} " + " ".join(f"{m:>10}" for m in methods) + "   (expansions)")
    ratios = {m: [] for m in methods}
    tally = {}
    for name in args.domains.split(","):
        folder = SHARED / name
        problems = sorted(p for p in folder.glob("p*.pddl"))
        train, test = problems[:args.train], problems[args.train:args.train + args.test]
        models = {}
        for method in methods:
            model = work / f"{name}-{method}.json"
            code, out, _ = tamp("learn", "--heuristic", folder, *train, "-o", model, "--time-limit", args.train_time,
                                "--method", method)
            if code != 0:
                print(f"{name:16} {method}: training failed: {out.strip().splitlines()[-1]}")
                continue
            models[method] = model
            chosen = json.loads(model.read_text()).get("selection", {})
            if chosen:
                print(f"{name:16} {method} chose {chosen['method']} {chosen.get('expanded', '')}")
        for problem in test:
            hff = search_stats(folder / "domain.pddl", problem, "hff", args.time_limit)
            cells = []
            for method in methods:
                if method not in models:
                    cells.append("-")
                    continue
                learned = search_stats(folder / "domain.pddl", problem, f"learned(model={models[method]})",
                                       args.time_limit)
                cells.append(f"{learned['expansions']:.0f}" if learned["solved"] else "-")
                few, many = tally.setdefault((name, method), [0, 0])
                if hff["solved"] and learned["solved"]:
                    ratio = max(learned["expansions"], 1) / max(hff["expansions"], 1)
                    ratios[method].append(ratio)
                    tally[name, method] = [few + (ratio < 1), many + (ratio > 1)]
                elif learned["solved"] != hff["solved"]:
                    tally[name, method] = [few + learned["solved"], many + hff["solved"]]
            shown = f"{hff['expansions']:.0f}" if hff["solved"] else "-"
            print(f"{name:16} {problem.stem:8} {shown:>8} " + " ".join(f"{c:>10}" for c in cells), flush=True)
    print("\nlearned / h_FF expansions (geometric mean over problems both solve); fewer / more, per domain:")
    for method in methods:
        mean = statistics.geometric_mean(ratios[method]) if ratios[method] else None
        per_domain = ", ".join(f"{d} {f}/{m}" for (d, me), (f, m) in tally.items() if me == method)
        print(f"  {method:10} {'-' if mean is None else format(mean, '.2f')}   {per_domain}")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("part", choices=("samplers", "heuristic"))
    parser.add_argument("--work", default="/tmp/bench_learn")
    parser.add_argument("--train", default=None, help="samplers: training seeds (0-49); heuristic: problems (4)")
    parser.add_argument("--test", default=None, help="samplers: test seeds (100-119); heuristic: problems (3)")
    parser.add_argument("--examples", default=",".join(EXAMPLES))
    parser.add_argument("--transfer", default="100-109",
                        help="samplers: seeds of the two-obstacle scene planned with blocked's model ('' for none)")
    parser.add_argument("--domains", default=",".join(DOMAINS))
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--train-time", type=float, default=20.0)
    parser.add_argument("--json", default=None, help="also write the samplers' table as JSON")
    parser.add_argument("--methods", default="regression,rank,select",
                        help="heuristic: the `tamp learn --method`s to compare with h_FF")
    args = parser.parse_args(argv)
    if args.part == "samplers":
        args.train, args.test = args.train or "0-49", args.test or "100-119"
        return samplers(args)
    args.train, args.test = int(args.train or 4), int(args.test or 3)
    return heuristic(args)


if __name__ == "__main__":
    sys.exit(main())
