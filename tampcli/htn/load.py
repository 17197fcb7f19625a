"""HDDL files -> checked HTN model; and telling an HDDL task from a PDDL one."""
from __future__ import annotations

from typing import TYPE_CHECKING

from ..lang import check, read_sources
from ..lang.detect import is_hddl  # noqa: F401  (re-exported: tampcli.htn.is_hddl)
from ..lang.errors import Diagnostic, SourceError
from ..lang.hddl_model import HtnDomain, HtnProblem
from ..lang.parser import parse_file

if TYPE_CHECKING:   # pathlib (and the urllib.parse, ipaddress it imports) would cost every `tamp plan`
    from pathlib import Path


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


# lang.check runs the HTN checks on an HDDL model; the name stays for the HTN code that uses it
check_htn = check


def load_htn(domain_path: str | Path, problem_path: str | Path, *, strict: bool = False):
    """Parse and check an HDDL domain and problem: (domain, problem, warnings)."""
    domain = parse_htn_domain(domain_path)
    problem = parse_htn_problem(problem_path)
    warnings = check(domain, problem, strict=strict, sources=read_sources(domain_path, problem_path))
    return domain, problem, warnings
