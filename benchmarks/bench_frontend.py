"""Parse speed: tamp against the `pddl` package and Fast Downward's translator parser.

For the largest problem of every domain in ../shared/benchmarks/classical (with its domain
file), each parser parses domain + problem; the figure is the best of --repeat runs after
one warm-up (so grammar construction, paid once per process by every parser, is left out
and reported separately). Prints per-file times, the ratios, and their geometric means.

    python benchmarks/bench_frontend.py [--repeat 5] [--all]

A peer that is not installed, or that fails on a file, is shown as '-' and left out of the
ratios for that file.
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from shared_folder import shared_benchmarks  # noqa: E402

SHARED = shared_benchmarks("classical")


def problems(all_files: bool):
    for ddir in sorted(p for p in SHARED.iterdir() if p.is_dir()):
        probs = sorted(ddir.glob("p[0-9]*.pddl"))
        if not probs:
            continue
        chosen = probs if all_files else [max(probs, key=lambda p: p.stat().st_size)]
        for prob in chosen:
            dom = ddir / f"domain-{prob.stem}.pddl"
            if not dom.exists():
                dom = ddir / "domain.pddl"
            yield ddir.name, dom, prob


def tamp_parser():
    from tampcli.lang import parse_domain, parse_problem

    def parse(dom, prob):
        parse_domain(dom)
        parse_problem(prob)
    return parse


def pddl_package_parser():
    try:
        from pddl import parse_domain, parse_problem
    except ImportError:
        return None

    def parse(dom, prob):
        parse_domain(str(dom))
        parse_problem(str(prob))
    return parse


def fast_downward_parser():
    try:
        saved = sys.argv
        sys.argv = [saved[0], "domain", "problem"]  # FD's options module parses argv on import
        from fast_downward.translate import pddl_parser
    except ImportError:
        return None
    finally:
        sys.argv = saved

    def parse(dom, prob):
        pddl_parser.open(str(dom), str(prob))
    return parse


def best_time(parse, dom, prob, repeat):
    try:
        parse(dom, prob)  # warm-up
    except Exception as exc:  # a peer that cannot read the file
        return None, f"{type(exc).__name__}"
    best = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        parse(dom, prob)
        best = min(best, time.perf_counter() - t)
    return best, None


def geomean(xs):
    xs = [x for x in xs if x]
    return statistics.geometric_mean(xs) if xs else float("nan")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--all", action="store_true", help="every problem, not only the largest per domain")
    args = ap.parse_args(argv)
    if not SHARED.exists():
        print(f"no benchmarks at {SHARED}: nothing to measure")
        return 0

    setups = {}
    parsers = {}
    for name, make in (("tamp", tamp_parser), ("pddl", pddl_package_parser), ("fd", fast_downward_parser)):
        t = time.perf_counter()
        p = make()
        if p is not None:
            parsers[name] = p
        setups[name] = time.perf_counter() - t
    # grammar construction happens at first use for tamp: time one tiny parse
    t = time.perf_counter()
    from tampcli.lang import parse_text
    parse_text("(define (domain d))")
    setups["tamp"] += time.perf_counter() - t

    print("setup (import + grammar), s: " + ", ".join(f"{k} {v:.3f}" for k, v in setups.items() if k in parsers))
    missing = [n for n in ("pddl", "fd") if n not in parsers]
    if missing:
        print("not installed (make peers): " + ", ".join(missing))
    header = f"{'domain':16} {'problem':10} {'KB':>6} {'tamp ms':>9} {'pddl ms':>9} {'fd ms':>9} {'pddl/tamp':>10} {'fd/tamp':>8}"
    print(header)
    print("-" * len(header))
    ratios = {"pddl": [], "fd": []}
    for domain, dom, prob in problems(args.all):
        times = {}
        for name, parse in parsers.items():
            times[name], err = best_time(parse, dom, prob, args.repeat)
            if err and name == "tamp":
                print(f"tamp failed on {prob}: {err}")
        kb = (dom.stat().st_size + prob.stat().st_size) / 1024
        row = f"{domain:16} {prob.stem:10} {kb:6.0f}"
        for name in ("tamp", "pddl", "fd"):
            t = times.get(name)
            row += f" {t * 1000:9.2f}" if t else f" {'-':>9}"
        for name, width in (("pddl", 10), ("fd", 8)):
            t, base = times.get(name), times.get("tamp")
            if t and base:
                ratios[name].append(t / base)
                row += f" {t / base:{width}.1f}x"
            else:
                row += f" {'-':>{width + 1}}"
        print(row)
    print("-" * len(header))
    for name in ("pddl", "fd"):
        if ratios[name]:
            print(f"{name}/tamp parse time: geometric mean {geomean(ratios[name]):.1f}x, "
                  f"min {min(ratios[name]):.1f}x, max {max(ratios[name]):.1f}x over {len(ratios[name])} files "
                  f"(target for pddl: >= 5x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
