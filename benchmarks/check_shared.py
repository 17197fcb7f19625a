"""Parse and check every shared benchmark file; exit non-zero if any has an error.

    python benchmarks/check_shared.py [BENCHMARKS_DIR]     (default: ../shared/benchmarks)

Classical: every domain file alone, and every problem with its domain (domain-pNN.pddl where
there is one, else domain.pddl; orig-domain.pddl too). PDDLStream: every domain file alone,
and domain.pddl with problem.pddl where the example has one. Warnings are fine and are
counted by kind; an error is a failure.
"""
from __future__ import annotations

import re
import sys
import time
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tampcli.lang import Reporter, SourceError, parse_domain, parse_problem  # noqa: E402
from tampcli.lang.checks import check_domain, check_problem  # noqa: E402

DEFAULT_DIR = Path(__file__).resolve().parents[2] / "shared" / "benchmarks"
STREAM_KEYWORDS = {"and", "or", "not", "define", "stream", "imply", "exists", "forall", "="}


def stream_predicates(stream_file: Path) -> dict[str, int]:
    """Predicates a PDDLStream stream file mentions, name -> arity.

    A stand-in until tamp parses stream files (a later issue): atoms are `(name ?v ...)`
    with only variables or @constants as arguments, anywhere outside comments.
    """
    if not stream_file.exists():
        return {}
    text = re.sub(r";[^\n]*", " ", stream_file.read_text()).lower()
    out = {}
    for name, args in re.findall(r"\(\s*([a-z][\w-]*)((?:\s+[?@][\w-]+)*)\s*\)", text):
        if name not in STREAM_KEYWORDS:
            out.setdefault(name, len(args.split()))
    return out


def run(label: str, domain_file: Path, problem_file: Path | None = None, **options) -> list:
    """Diagnostics of one check (a SourceError's included), as (severity, message) pairs."""
    sources = {}
    reporter = None
    try:
        domain = parse_domain(domain_file)
        sources[str(domain_file)] = domain_file.read_text(encoding="utf-8", errors="replace")
        reporter = Reporter(sources=sources, limit=50)
        check_domain(domain, reporter)
        if problem_file is not None and not reporter.error_count:
            problem = parse_problem(problem_file)
            sources[str(problem_file)] = problem_file.read_text(encoding="utf-8", errors="replace")
            check_problem(domain, problem, reporter, **options)
    except SourceError as exc:
        return list(exc.diagnostics)
    return list(reporter.diagnostics)


def tasks(root: Path):
    classical = root / "classical"
    for folder in sorted(p for p in classical.iterdir() if p.is_dir()):
        domains = sorted(folder.glob("*domain*.pddl"))
        for d in domains:
            yield f"classical/{folder.name}/{d.name}", d, None, {}
        for problem in sorted(folder.glob("p[0-9]*.pddl")):
            own = folder / f"domain-{problem.name}"
            pair_with = [own] if own.exists() else [d for d in domains if "-p" not in d.name]
            for d in pair_with:
                yield f"classical/{folder.name}/{problem.name} with {d.name}", d, problem, {}
    pddlstream = root / "pddlstream"
    for folder in sorted(p for p in pddlstream.iterdir() if p.is_dir()):
        for d in sorted(folder.glob("domain*.pddl")):
            yield f"pddlstream/{folder.name}/{d.name}", d, None, {}
        problem = folder / "problem.pddl"
        if problem.exists():
            options = dict(extra_predicates=stream_predicates(folder / "stream.pddl"), objects_from_init=True)
            yield f"pddlstream/{folder.name}/problem.pddl", folder / "domain.pddl", problem, options


def main(argv: list[str]) -> int:
    root = Path(argv[1]) if len(argv) > 1 else DEFAULT_DIR
    if not root.is_dir():
        print(f"no benchmarks at {root}")
        return 2
    checked, failed, warnings = 0, 0, Counter()
    start = time.perf_counter()
    for label, domain_file, problem_file, options in tasks(root):
        checked += 1
        diagnostics = run(label, domain_file, problem_file, **options)
        errors = [d for d in diagnostics if d.severity == "error"]
        for d in diagnostics:
            if d.severity == "warning":
                warnings[re.sub(r"'[^']*'", "'…'", d.message)] += 1
        if errors:
            failed += 1
            print(f"FAIL {label}")
            for d in errors[:5]:
                print("  " + d.render().replace("\n", "\n  "))
    elapsed = time.perf_counter() - start
    print(f"\n{checked} checks ({failed} failed) in {elapsed:.2f} s")
    if warnings:
        print("warnings by kind:")
        for message, n in warnings.most_common():
            print(f"  {n:5d}  {message}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
