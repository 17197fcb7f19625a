"""The task a run file was planned for, parsed and checked from the run's own attachments."""
from __future__ import annotations

from ..lang import check, parse_text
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
    domain = parse_text(run.inputs["domain"].text, names["domain"])
    problem = parse_text(run.inputs["problem"].text, names["problem"])
    if not isinstance(domain, Domain) or not isinstance(problem, Problem):
        raise RunFileError(run.path, "the attachments named domain and problem are not a PDDL domain and problem")
    check(domain, problem, sources={names[r]: run.inputs[r].text for r in names})
    return domain, problem
