"""Parse time: tamp's LALR driver against lark's own LALR parser, on every shared file.

Parses every IPC classical .pddl and HTN .hddl file of ../shared/benchmarks with
(a) tamp's driver (tampcli/lang/lalr) and (b) a lark.Lark(parser='lalr') built once from
grammars/*.lark, both feeding the same builder (the model is what tamp needs). The figure per
file is the best of --repeat runs; the totals are per family. The one-time cost of getting a
parser (importing it and loading or compiling its tables) is measured in fresh processes.

    python benchmarks/bench_parse.py [--repeat 3]
    python benchmarks/bench_parse.py --cold      # where a fresh process's HDDL parse and check goes
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from shared_folder import shared_benchmarks  # noqa: E402

SHARED = shared_benchmarks()
FAMILIES = (("classical", "pddl", "*.pddl"), ("htn", "hddl", "*.hddl"))


def files(family: str, pattern: str):
    return sorted((SHARED / family).rglob(pattern))


# lark's parser of a grammar feeding tamp's builder, as tamp's parser._parser gives the driver:
# run here and in the `tamp check` processes below
LARK_PARSER = """
import functools, importlib, os
import lark
from tampcli.lang import build, parser
from tampcli.lang.lalr import GRAMMAR_DIR, LARK_OPTIONS

@functools.lru_cache(maxsize=None)
def lark_parser(grammar, cache=False):
    module_name, class_name = parser.BUILDERS[grammar].split(':')
    builder = getattr(importlib.import_module(module_name), class_name)()
    build.Token = lark.Token        # the builder tells tokens from built values by their class
    return lark.Lark.open(os.path.join(GRAMMAR_DIR, grammar + '.lark'), transformer=builder, cache=cache,
                          **LARK_OPTIONS), builder
"""


def parsers(grammar: str) -> dict:
    """kind -> parse(name, lowered text), the driver's and lark's, both building tamp's model."""
    import lark

    from tampcli.lang import build, parser
    from tampcli.lang.lalr import Token

    namespace: dict = {}
    exec(LARK_PARSER, namespace)
    made = {"driver": (parser._parser(grammar), Token), "lark": (namespace["lark_parser"](grammar), lark.Token)}

    def parse_with(kind):
        (automaton, builder), token_class = made[kind]

        def parse(name, text):
            build.Token = token_class
            builder.file = name
            return automaton.parse(text)
        return parse
    return {kind: parse_with(kind) for kind in made}


def best(parse, name, text, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        parse(name, text)
        times.append(time.perf_counter() - start)
    return min(times)


# the one-time cost, each in a fresh process after tampcli.lang (which tamp needs in any case)
# is imported: import + tables (driver) or import + grammar (lark), for the pddl grammar
_OPEN = "lark.Lark.open('grammars/pddl.lark', parser='lalr', lexer='contextual', maybe_placeholders=False"
LOADS = {
    "driver: import + automaton tables": "from tampcli.lang.lalr import load_parser; load_parser('pddl', None)",
    "lark: import only": "import lark",
    "lark: import + grammar compiled": f"import lark; {_OPEN})",
    "lark: import + parser loaded from cache=": f"import lark; {_OPEN}, cache=CACHE)",
}


def load_time(code: str, repeat: int, cache: str) -> float:
    script = (f"import tampcli.lang, time; CACHE = {cache!r}; t = time.perf_counter(); {code}; "
              "print(time.perf_counter() - t)")
    runs = [float(subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True,
                                 check=True).stdout) for _ in range(repeat)]
    return min(runs)


GRIPPER = ROOT / "tests" / "data" / "gripper"
# `tamp check` on a tiny task, the parser as tamp has it, or swapped for lark's (built with cache=)
CHECK = ("import sys; sys.argv = ['tamp', 'check', {domain!r}, {problem!r}]\n{swap}"
         "from tampcli.entry import main\ntry:\n    main()\nexcept SystemExit:\n    pass\n")


def swap_to_lark(cache: str) -> str:
    return LARK_PARSER + f"parser._parser = functools.partial(lark_parser, cache={cache!r})\n"


def check_wall(swap: str, repeat: int) -> float:
    script = CHECK.format(domain=str(GRIPPER / "domain.pddl"), problem=str(GRIPPER / "p01.pddl"), swap=swap)
    subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, check=True)   # writes a cache
    runs = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, check=True)
        runs.append(time.perf_counter() - start)
    return min(runs)


# one HTN problem's load in a fresh process (as `tamp plan` has it: the model already imported),
# in pieces: the lazy imports, the lexer's regex compiles, the domain's parse, the problem's, the checks
COLD = """import re, sys, time
import tampcli.htn.load as load
import tampcli.lang.lalr.driver as driver
clock = time.perf_counter
compiling = [0.0]
def timed_compile(*args, compile=re.compile):
    start = clock(); pattern = compile(*args); compiling[0] += clock() - start; return pattern
driver.re = type(re)("re"); driver.re.compile = timed_compile
t0 = clock(); import tampcli.lang.lalr.hddl_automaton, tampcli.lang.hddl_build, tampcli.lang.hddl_checks
t1 = clock(); domain = load.parse_htn_domain(sys.argv[1])
t2 = clock(); problem = load.parse_htn_problem(sys.argv[2])
t3 = clock(); load.check(domain, problem, strict=False, sources=load.read_sources(sys.argv[1], sys.argv[2]))
t4 = clock(); print(t4 - t0, t1 - t0, compiling[0], t2 - t1 - compiling[0], t3 - t2, t4 - t3)
"""
COLD_PIECES = ("all", "imports", "regex compiles", "domain parse", "problem parse", "checks")


def cold_htn() -> None:
    """Median over the shared HTN problems of each piece of a fresh process's load (seconds)."""
    rows = []
    for domain in sorted((SHARED / "htn").glob("*/domain.hddl")):
        for problem in sorted(domain.parent.glob("p*.hddl")):
            out = subprocess.run([sys.executable, "-c", COLD, str(domain), str(problem)], cwd=ROOT,
                                 capture_output=True, text=True)
            if out.returncode == 0:
                rows.append([float(x) for x in out.stdout.split()])
    print(f"{len(rows)} HTN problems, each in a fresh process; median ms:")
    for i, piece in enumerate(COLD_PIECES):
        values = sorted(row[i] for row in rows)
        print(f"  {piece:15} {values[len(values) // 2] * 1000:6.2f}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cold", action="store_true", help="only the HTN problems' load in fresh processes, in pieces")
    args = ap.parse_args(argv)
    if not SHARED.exists():
        print(f"no benchmarks at {SHARED}: nothing to measure")
        return 0
    if args.cold:
        cold_htn()
        return 0
    from tampcli.lang.parser import _lower

    print(f"{'family':10} {'files':>5} {'KB':>6} {'driver s':>9} {'lark s':>9} {'lark/driver':>12} {'saved':>6}")
    totals = {"driver": 0.0, "lark": 0.0}
    for family, grammar, pattern in FAMILIES:
        family_parsers = parsers(grammar)
        family_totals = dict.fromkeys(family_parsers, 0.0)
        size = count = 0
        for path in files(family, pattern):
            text = _lower(path.read_text(encoding="utf-8", errors="replace").lstrip("\ufeff"))
            try:
                times = {kind: best(parse, str(path), text, args.repeat) for kind, parse in family_parsers.items()}
            except Exception as exc:      # a file tamp refuses: left out for both
                print(f"  skipped {path.relative_to(SHARED)}: {type(exc).__name__}")
                continue
            for kind, t in times.items():
                family_totals[kind] += t
            size += len(text)
            count += 1
        for kind in totals:
            totals[kind] += family_totals[kind]
        d, k = family_totals["driver"], family_totals["lark"]
        print(f"{family:10} {count:5} {size / 1024:6.0f} {d:9.3f} {k:9.3f} {k / d:11.2f}x {1 - d / k:6.0%}")
    d, k = totals["driver"], totals["lark"]
    print(f"{'total':10} {'':5} {'':6} {d:9.3f} {k:9.3f} {k / d:11.2f}x {1 - d / k:6.0%}")
    print("one-time load, best of 5 fresh processes (pddl grammar):")
    with tempfile.TemporaryDirectory() as scratch:
        cache = os.path.join(scratch, "pddl.lark-cache")
        for what, code in LOADS.items():
            print(f"  {what:45} {load_time(code, 5, cache) * 1000:7.1f} ms")
        tiny = {kind: sum(best(parse, "gripper", _lower(path.read_text()), args.repeat)
                          for path in (GRIPPER / "domain.pddl", GRIPPER / "p01.pddl"))
                for kind, parse in parsers("pddl").items()}
        print(f"gripper domain + p01 parsed: driver {tiny['driver'] * 1000:.1f} ms, lark {tiny['lark'] * 1000:.1f} ms")
        walls = {"driver": check_wall("", 7),
                 "lark (cache=)": check_wall(swap_to_lark(os.path.join(scratch, "check.lark-cache")), 7)}
        print("`tamp check` gripper p01, wall, best of 7: "
              + ", ".join(f"{kind} {wall * 1000:.1f} ms" for kind, wall in walls.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
