"""Parse and check every shared benchmark file; exit non-zero if any has an error.

    python benchmarks/check_shared.py [BENCHMARKS_DIR]     (default: ../shared/benchmarks)

Classical: every domain file alone, and every problem with its domain (domain-pNN.pddl where
there is one, else domain.pddl; orig-domain.pddl too). PDDLStream: every domain file alone,
every stream file (stream.pddl, optimizer.pddl) parsed with the stream grammar and checked
against domain.pddl, and domain.pddl with problem.pddl where the example has one, the
predicates of its stream.pddl allowed in :init and objects taken from :init, as PDDLStream
users write them (the problem is not checked against the streams: upstream builds the real
instances in Python, see benchmarks/check_streams.py). Warnings are fine and are counted by
kind; an error is a failure.
"""
from __future__ import annotations

import re
import sys
import time
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tampcli.lang import Reporter, SourceError, parse_domain, parse_file, parse_problem  # noqa: E402
from tampcli.lang.checks import check_domain, check_problem  # noqa: E402
from tampcli.lang.stream_checks import check_streams, stream_problem_options  # noqa: E402
from tampcli.lang.stream_model import StreamFile  # noqa: E402
from shared_folder import shared_benchmarks  # noqa: E402

DEFAULT_DIR = shared_benchmarks()
NO_STREAMS = StreamFile("none")


def run(label: str, domain_file: Path, problem_file: Path | None = None, stream_file: Path | None = None,
        pddlstream: bool = False) -> list:
    """Diagnostics of one check (a SourceError's included), as (severity, message) pairs.

    A stream file without a problem: the stream file's own diagnostics against the domain (the
    domain's are its own check's). A PDDLStream problem: checked with the predicates of its
    stream file, if any, and objects from :init."""
    sources = {}
    reporter = None
    try:
        domain = parse_domain(domain_file)
        sources[str(domain_file)] = domain_file.read_text(encoding="utf-8", errors="replace")
        reporter = Reporter(sources=sources, limit=50)
        check_domain(domain, reporter)
        streams = None
        if stream_file is not None:
            streams = parse_file(stream_file, grammar="stream")
            sources[str(stream_file)] = stream_file.read_text(encoding="utf-8", errors="replace")
        if reporter.error_count:
            return list(reporter.diagnostics)
        if problem_file is not None:
            problem = parse_problem(problem_file)
            sources[str(problem_file)] = problem_file.read_text(encoding="utf-8", errors="replace")
            options = stream_problem_options(streams or NO_STREAMS) if pddlstream else {}
            check_problem(domain, problem, reporter, **options)
        elif streams is not None:
            reporter = Reporter(sources=sources, limit=50)
            check_streams(domain, streams, reporter)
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
        domain = folder / "domain.pddl"
        for d in sorted(folder.glob("domain*.pddl")):
            yield f"pddlstream/{folder.name}/{d.name}", d, None, {}
        for s in sorted(folder.glob("*.pddl")):
            if not s.name.startswith(("domain", "problem")):
                yield f"pddlstream/{folder.name}/{s.name}", domain, None, {"stream_file": s}
        problem = folder / "problem.pddl"
        if problem.exists():
            stream_file = folder / "stream.pddl"
            options = {"stream_file": stream_file if stream_file.exists() else None, "pddlstream": True}
            yield f"pddlstream/{folder.name}/problem.pddl", domain, problem, options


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
