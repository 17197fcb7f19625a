"""Parse and check every shared PDDLStream stream file against its domain; exit 1 on an error.

    python benchmarks/check_streams.py [PDDLSTREAM_DIR]     (default: ../shared/benchmarks/pddlstream)

For each example folder: the domain files alone, each stream file (stream.pddl, optimizer.pddl)
against domain.pddl, and problem.pddl (where there is one) with the stream predicates as
extra predicates and objects taken from :init, as PDDLStream users write them. The problem is
not checked against the streams: upstream builds the real instances in Python, and
cashpoint's problem.pddl is another encoding than its stream file (its README says so).
Warnings are fine and are counted by kind; an error is a failure.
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

DEFAULT_DIR = shared_benchmarks("pddlstream")


def check_folder(folder: Path) -> list[tuple[str, list]]:
    """(label, diagnostics) for each check of one example folder."""
    out = []
    domain_file = folder / "domain.pddl"
    for d in sorted(folder.glob("domain*.pddl")):
        out.append((f"{folder.name}/{d.name}", _run(d)))
    for s in sorted(folder.glob("*.pddl")):
        if s.name.startswith(("domain", "problem")):
            continue
        out.append((f"{folder.name}/{s.name}", _run(domain_file, stream_file=s)))
    problem = folder / "problem.pddl"
    if problem.exists():
        stream_file = folder / "stream.pddl"
        out.append((f"{folder.name}/problem.pddl",
                    _run(domain_file, stream_file if stream_file.exists() else None, problem)))
    return out


def _run(domain_file: Path, stream_file: Path | None = None, problem_file: Path | None = None) -> list:
    reporter = Reporter(limit=50)
    try:
        domain = parse_domain(domain_file)
        reporter.sources[str(domain_file)] = domain_file.read_text(encoding="utf-8", errors="replace")
        check_domain(domain, reporter)
        streams = problem = None
        if stream_file is not None:
            streams = parse_file(stream_file, grammar="stream")
            reporter.sources[str(stream_file)] = stream_file.read_text(encoding="utf-8", errors="replace")
        if problem_file is not None:
            problem = parse_problem(problem_file)
            reporter.sources[str(problem_file)] = problem_file.read_text(encoding="utf-8", errors="replace")
            check_problem(domain, problem, reporter, **stream_problem_options(streams or StreamFile("none")))
        elif streams is not None:
            check_streams(domain, streams, reporter)
    except SourceError as exc:
        return list(exc.diagnostics)
    return list(reporter.diagnostics)


def main(argv: list[str]) -> int:
    root = Path(argv[1]) if len(argv) > 1 else DEFAULT_DIR
    if not root.is_dir():
        print(f"no PDDLStream benchmarks at {root}")
        return 2
    start = time.perf_counter()
    outcomes = [(label, diagnostics) for folder in sorted(p for p in root.iterdir() if p.is_dir())
                for label, diagnostics in check_folder(folder)]
    failed = 0
    for label, diagnostics in outcomes:
        errors = [d for d in diagnostics if d.severity == "error"]
        failed += bool(errors)
        print(f"{'FAIL' if errors else 'ok  '} {label:<40} {len(diagnostics) - len(errors):>3} warnings")
        for d in errors[:5]:
            print("  " + d.render().replace("\n", "\n  "))
    kinds = Counter(re.sub(r"'[^']*'", "'…'", d.message) for _, ds in outcomes for d in ds if d.severity == "warning")
    print(f"\n{len(outcomes)} checks ({failed} failed) in {time.perf_counter() - start:.2f} s; warnings: "
          + "; ".join(f"{n} x {message}" for message, n in kinds.most_common()))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
