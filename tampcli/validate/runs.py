"""The task a run file was planned for, parsed and checked from the run's own attachments."""
from __future__ import annotations

from ..lang import check, parse_text
from ..lang.detect import is_hddl_text
from ..lang.model import Domain, Problem
from ..record import Run, RunFileError


def source_name(run: Run, role: str) -> str:
    """How messages name an attached file: 'run.mcap[domain.pddl]'."""
    return f"{run.path}[{run.inputs[role].name}]"


def parsed_attachments(run: Run, grammar: str | None = None, kinds: tuple[type, type] = (Domain, Problem)):
    """(domain, problem, role -> source name) of the run's attached domain and problem, parsed
    (`grammar` None: HDDL when either is, else PDDL) as `kinds`, not checked; RunFileError when
    one is missing or they are not a domain and a problem."""
    for role in ("domain", "problem"):
        if role not in run.inputs:
            have = ", ".join(sorted(run.inputs)) or "none"
            raise RunFileError(run.path, f"the run file has no {role} attachment (attachments: {have})")
    names = {role: source_name(run, role) for role in ("domain", "problem")}
    if grammar is None:
        grammar = "hddl" if any(is_hddl_text(run.inputs[r].text, run.inputs[r].name) for r in names) else "pddl"
    domain = parse_text(run.inputs["domain"].text, names["domain"], grammar)
    problem = parse_text(run.inputs["problem"].text, names["problem"], grammar)
    if not isinstance(domain, kinds[0]) or not isinstance(problem, kinds[1]):
        article = "an" if grammar == "hddl" else "a"
        raise RunFileError(run.path, f"the attachments named domain and problem are not {article} {grammar.upper()} "
                                     "domain and problem")
    return domain, problem, names


def task_of_run(run: Run) -> tuple[Domain, Problem]:
    """The run's domain and problem; a located error if they do not parse or check."""
    domain, problem, names = parsed_attachments(run)
    check(domain, problem, sources={names[r]: run.inputs[r].text for r in names})   # HDDL: the HTN checks too
    return domain, problem
