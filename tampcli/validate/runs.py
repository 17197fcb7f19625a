"""The task a run file was planned for, parsed and checked from the run's own attachments."""
from __future__ import annotations

from ..lang import check, parse_text
from ..lang.detect import is_hddl_text
from ..lang.model import Domain, Problem
from ..record import Run, RunFileError


def source_name(run: Run, role: str) -> str:
    """How messages name an attached file: 'run.mcap[domain.pddl]'."""
    return f"{run.path}[{run.inputs[role].name}]"


def task_of_run(run: Run) -> tuple[Domain, Problem]:
    """The run's domain and problem; a located error if they do not parse or check."""
    for role in ("domain", "problem"):
        if role not in run.inputs:
            have = ", ".join(sorted(run.inputs)) or "none"
            raise RunFileError(run.path, f"the run file has no {role} attachment (attachments: {have})")
    names = {role: source_name(run, role) for role in ("domain", "problem")}
    hddl = any(is_hddl_text(run.inputs[r].text, run.inputs[r].name) for r in names)
    grammar = "hddl" if hddl else "pddl"
    domain = parse_text(run.inputs["domain"].text, names["domain"], grammar)
    problem = parse_text(run.inputs["problem"].text, names["problem"], grammar)
    if not isinstance(domain, Domain) or not isinstance(problem, Problem):
        raise RunFileError(run.path, f"the attachments named domain and problem are not a {grammar.upper()} "
                                     "domain and problem")
    check(domain, problem, sources={names[r]: run.inputs[r].text for r in names})   # HDDL: the HTN checks too
    return domain, problem
