"""The language front end: files -> checked, typed model.

    domain = parse_domain("domain.pddl")
    domain, problem, warnings = load_task("domain.pddl", "problem.pddl")
"""
from __future__ import annotations

import os
import sys

from .errors import Diagnostic, Reporter, SourceError, TampError
from .model import Domain, Problem
from .parser import parse_domain, parse_file, parse_problem, parse_text, read_source, strip_bom

__all__ = [
    "Diagnostic", "Domain", "Problem", "Reporter", "SourceError", "TampError",
    "check", "load_task", "parse_domain", "parse_file", "parse_problem", "parse_text", "read_source", "read_sources",
]


def check(domain: Domain, problem: Problem | None = None, *, strict: bool = False,
          sources: dict[str, str] | None = None, limit: int = 20) -> list[Diagnostic]:
    """Semantic checks; raises SourceError listing every error found (up to `limit`), returns the warnings.
    An HDDL model (hddl_model.HtnDomain) gets the HTN checks too."""
    # an HDDL model exists only if its module was imported: a classical run need not import it
    hddl_model = sys.modules.get(f"{__name__}.hddl_model")
    if hddl_model is not None and isinstance(domain, hddl_model.HtnDomain):
        from .hddl_checks import check_htn_domain as check_domain, check_htn_problem as check_problem
    else:
        from .checks import check_domain, check_problem

    reporter = Reporter(sources=sources or {}, limit=limit, strict=strict)
    check_domain(domain, reporter)
    if problem is not None and not reporter.error_count:
        check_problem(domain, problem, reporter)
    reporter.raise_if_errors()
    return reporter.warnings


def load_task(domain_path: str | os.PathLike, problem_path: str | os.PathLike, *, strict: bool = False):
    """Parse and check a domain and a problem: (domain, problem, warnings)."""
    domain = parse_domain(domain_path)
    problem = parse_problem(problem_path)
    sources = read_sources(domain_path, problem_path)
    warnings = check(domain, problem, strict=strict, sources=sources)
    return domain, problem, warnings


def read_sources(*paths) -> dict[str, str]:
    """Each readable regular file's text by its path: what located errors quote their lines from
    (a pipe or a device was read once already; it is not read again)."""
    import stat

    from .parser import MAX_FILE_BYTES

    out = {}
    for p in paths:
        try:
            if not stat.S_ISREG(os.stat(p).st_mode):
                continue
            with open(p, encoding="utf-8", errors="replace") as f:
                out[str(p)] = strip_bom(f.read(MAX_FILE_BYTES))
        except OSError:
            pass
    return out
