"""HDDL files -> checked HTN model; and telling an HDDL task from a PDDL one."""
from __future__ import annotations

from pathlib import Path

from ..lang.detect import is_hddl  # noqa: F401  (re-exported: tampcli.htn.is_hddl)
from ..lang.errors import Diagnostic, Reporter, SourceError
from ..lang.hddl_checks import check_htn_domain, check_htn_problem
from ..lang.hddl_model import HtnDomain, HtnProblem
from ..lang.parser import parse_file


def _parse_as(path, kind, expected: str, other: str):
    result = parse_file(path, grammar="hddl")
    if not isinstance(result, kind):
        raise SourceError(Diagnostic(result.loc, f"this is a {other} file, but a {expected} file is expected here",
                                     hint="the domain comes first: tamp COMMAND DOMAIN PROBLEM"))
    return result


def parse_htn_domain(path: str | Path) -> HtnDomain:
    return _parse_as(path, HtnDomain, "domain", "problem")


def parse_htn_problem(path: str | Path) -> HtnProblem:
    return _parse_as(path, HtnProblem, "problem", "domain")


def check_htn(domain: HtnDomain, problem: HtnProblem | None = None, *, strict: bool = False,
              sources: dict[str, str] | None = None, limit: int = 20):
    """The HDDL checks; raises SourceError listing the errors, returns the warnings."""
    reporter = Reporter(sources=sources or {}, limit=limit, strict=strict)
    check_htn_domain(domain, reporter)
    if problem is not None and not reporter.error_count:
        check_htn_problem(domain, problem, reporter)
    reporter.raise_if_errors()
    return reporter.warnings


def load_htn(domain_path: str | Path, problem_path: str | Path, *, strict: bool = False):
    """Parse and check an HDDL domain and problem: (domain, problem, warnings)."""
    domain = parse_htn_domain(domain_path)
    problem = parse_htn_problem(problem_path)
    sources = {}
    for p in (domain_path, problem_path):
        try:
            sources[str(p)] = Path(p).read_text(encoding="utf-8", errors="replace")
        except OSError:
            pass
    warnings = check_htn(domain, problem, strict=strict, sources=sources)
    return domain, problem, warnings
